// svg.cpp - the compact SVG writer (traced outlines, coloured polygons); see svg.h.
#include "wholetone/vector/svg.h"

#include <cmath>
#include <cstdio>

#include "wholetone/core/image_io.h"
#include "wholetone/imgproc/resize.h"

namespace wt {

namespace {

// Integer tenths of a pixel, halves rounded up for x and towards the top of
// the image for y: potrace's convention (it rounds half up with y pointing
// up), so identical outlines give identical path data. Exports in
// millimetres (Units) write hundredths of a millimetre the same way.
struct Units {
  double k = 1;              // document units per input unit (1: pixels)
  double mult = 10;          // written integers per document unit
  const char* scale = ".1";  // the group transform undoing mult
  long long x(double v) const { return (long long)std::floor(v * k * mult + 0.5); }
  long long y(double v) const { return (long long)std::ceil(v * k * mult - 0.5); }
};

class PathData {
 public:
  explicit PathData(std::string& out) : s_(out) {}
  void moveTo(long long x, long long y) {
    if (first_) {
      cmd('M');
      num(x);
      num(y);
      first_ = false;
    } else {
      cmd('m');
      num(x - cx_);
      num(y - cy_);
    }
    cx_ = sx_ = x;
    cy_ = sy_ = y;
  }
  void curveTo(long long x1, long long y1, long long x2, long long y2, long long x, long long y) {
    cmd('c');
    num(x1 - cx_), num(y1 - cy_), num(x2 - cx_), num(y2 - cy_), num(x - cx_), num(y - cy_);
    cx_ = x, cy_ = y;
  }
  void lineTo(long long x, long long y) {
    cmd('l');
    num(x - cx_), num(y - cy_);
    cx_ = x, cy_ = y;
  }
  void close() {
    s_ += 'z';
    last_ = 'z';
    needSep_ = false;
    cx_ = sx_, cy_ = sy_;
  }

 private:
  void cmd(char c) {
    // A repeated command letter may be omitted (after m, an implicit l).
    if (c == last_ && c != 'm' && c != 'M') return;
    s_ += c;
    last_ = c;
    needSep_ = false;
  }
  void num(long long v) {
    // Hand-rolled integer formatting (snprintf dominated the writer).
    char buf[24];
    char* e = buf + sizeof buf;
    char* p = e;
    unsigned long long u = v < 0 ? 0ull - (unsigned long long)v : (unsigned long long)v;
    do {
      *--p = char('0' + u % 10);
      u /= 10;
    } while (u);
    if (v < 0)
      *--p = '-';
    else if (needSep_)
      *--p = ' ';
    s_.append(p, size_t(e - p));
    needSep_ = true;
  }
  std::string& s_;
  char last_ = 0;
  bool needSep_ = false;
  bool first_ = true;
  long long cx_ = 0, cy_ = 0, sx_ = 0, sy_ = 0;
};

void appendOutline(PathData& pd, const Outline& o, const Units& u) {
  pd.moveTo(u.x(o.start.x), u.y(o.start.y));
  for (const Segment& s : o.segments) {
    switch (s.kind) {
      case SegmentKind::Curve:
        pd.curveTo(u.x(s.c[0].x), u.y(s.c[0].y), u.x(s.c[1].x), u.y(s.c[1].y), u.x(s.c[2].x),
                   u.y(s.c[2].y));
        break;
      case SegmentKind::Corner:
        pd.lineTo(u.x(s.c[1].x), u.y(s.c[1].y));
        pd.lineTo(u.x(s.c[2].x), u.y(s.c[2].y));
        break;
      case SegmentKind::Line: pd.lineTo(u.x(s.c[2].x), u.y(s.c[2].y)); break;
    }
  }
  if (o.closed) pd.close();
}

// Millimetres rounded to the hundredths the coordinates are written in.
std::string fmtMm(double v) { return formatNumber(std::floor(v * 100 + 0.5) / 100, 12); }

// Pixels (k = 1, tenths) or millimetres for a document `width` pixels wide
// and `physicalWidthMm` wide on paper (hundredths of a millimetre).
Units unitsFor(bool millimetres, double physicalWidthMm, int width) {
  Units u;
  if (millimetres && physicalWidthMm > 0 && width > 0) {
    u.k = physicalWidthMm / width;
    u.mult = 100;
    u.scale = ".01";
  }
  return u;
}

std::string base64(const std::vector<uint8_t>& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    uint32_t v = (uint32_t(in[i]) << 16) | (uint32_t(in[i + 1]) << 8) | in[i + 2];
    out += t[v >> 18];
    out += t[(v >> 12) & 63];
    out += t[(v >> 6) & 63];
    out += t[v & 63];
  }
  if (i < in.size()) {
    uint32_t v = uint32_t(in[i]) << 16;
    if (i + 1 < in.size()) v |= uint32_t(in[i + 1]) << 8;
    out += t[v >> 18];
    out += t[(v >> 12) & 63];
    out += i + 1 < in.size() ? t[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string hexColour(Rgb8 c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c.r, c.g, c.b);
  return buf;
}

// The document's opening: the XML declaration and "<svg xmlns=..."; the
// caller adds the size attributes and ">".
void openSvg(std::string& s) {
  s += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\"";
}

std::string fmt(double v) { return formatNumber(v, 4); }

}  // namespace

SvgOptions svgOptionsFromParams(const ParamSet& params) {
  SvgOptions o;
  o.fillRule = params.getChoice("fill-rule") == "nonzero" ? FillRule::NonZero : FillRule::EvenOdd;
  o.compound = params.getBool("compound-path");
  o.physicalWidthMm = params.get("physical-width");
  o.lineWidth = params.get("line-width");
  o.whiteBackground = params.getChoice("svg-background") == "white";
  return o;
}

Result<std::string> writeSvg(const Tracing& tr, const SvgOptions& opt,
                             const std::vector<StrokedOutline>& strokes) {
  if (!(opt.physicalWidthMm >= 0) || !std::isfinite(opt.physicalWidthMm))
    return invalidArgument("physical-width must be a finite number >= 0");
  if (!(opt.lineWidth > 0) || !std::isfinite(opt.lineWidth))
    return invalidArgument("line-width must be a finite number > 0");
  const int n = int(tr.paths.size());
  std::vector<std::vector<int>> holes(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const TracedPath& p = tr.paths[size_t(i)];
    if (!p.hole) continue;
    if (p.parent < 0 || p.parent >= n || tr.paths[size_t(p.parent)].hole)
      return invalidArgument("svg: hole path " + std::to_string(i) + " has an invalid parent " +
                             std::to_string(p.parent));
    holes[size_t(p.parent)].push_back(i);
  }
  std::string s;
  s.reserve(size_t(tr.segmentCount()) * 24 + 512);
  openSvg(s);
  const bool mm = opt.millimetreCoordinates && opt.physicalWidthMm > 0 && tr.width > 0;
  const Units u = unitsFor(mm, opt.physicalWidthMm, tr.width);
  std::string docW = std::to_string(tr.width), docH = std::to_string(tr.height);
  if (mm) {
    docW = fmtMm(opt.physicalWidthMm);
    docH = fmtMm(opt.physicalWidthMm * tr.height / tr.width);
    s += " width=\"" + docW + "mm\" height=\"" + docH + "mm\"";
  } else if (opt.physicalWidthMm > 0 && tr.width > 0) {
    double h = opt.physicalWidthMm * tr.height / tr.width;
    s += " width=\"" + fmt(opt.physicalWidthMm) + "mm\" height=\"" + fmt(h) + "mm\"";
  } else {
    s += " width=\"" + docW + "\" height=\"" + docH + "\"";
  }
  s += " viewBox=\"0 0 " + docW + " " + docH + "\">\n";
  if (opt.whiteBackground)
    s += "<rect width=\"" + docW + "\" height=\"" + docH + "\" fill=\"#fff\"/>\n";
  s += std::string("<g transform=\"scale(") + u.scale + ")\" fill=\"#000\"";
  if (opt.fillRule == FillRule::EvenOdd) s += " fill-rule=\"evenodd\"";
  s += ">\n";
  if (opt.compound) {
    s += "<path d=\"";
    PathData pd(s);
    for (const auto& p : tr.paths) appendOutline(pd, p.outline, u);
    s += "\"/>\n";
  } else {
    for (int i = 0; i < n; ++i) {
      if (tr.paths[size_t(i)].hole) continue;
      s += "<path d=\"";
      PathData pd(s);
      appendOutline(pd, tr.paths[size_t(i)].outline, u);
      for (int h : holes[size_t(i)]) appendOutline(pd, tr.paths[size_t(h)].outline, u);
      s += "\"/>\n";
    }
  }
  s += "</g>\n";
  for (int colour = 0; colour < 2; ++colour) {
    bool any = false;
    for (const auto& st : strokes) any = any || (st.white == (colour == 1));
    if (!any) continue;
    s += std::string("<g transform=\"scale(") + u.scale + ")\" fill=\"none\" stroke=\"";
    s += colour == 1 ? "#fff" : "#000";
    s += "\" stroke-width=\"" + fmt(opt.lineWidth * u.k * u.mult) +
         "\" stroke-linecap=\"round\" stroke-linejoin=\"round\">\n<path d=\"";
    PathData pd(s);
    for (const auto& st : strokes)
      if (st.white == (colour == 1)) appendOutline(pd, st.outline, u);
    s += "\"/>\n</g>\n";
  }
  s += "</svg>\n";
  return s;
}

std::string writeFillsSvg(int width, int height, const std::vector<SvgFill>& fills,
                          const ImageRGBA8& background, int backgroundScale, Rgb8 fallback,
                          double physicalWidthMm) {
  std::string s;
  openSvg(s);
  const bool mm = physicalWidthMm > 0 && std::isfinite(physicalWidthMm) && width > 0;
  const Units u = unitsFor(mm, physicalWidthMm, width);
  const std::string w = mm ? fmtMm(physicalWidthMm) : std::to_string(width),
                    h = mm ? fmtMm(physicalWidthMm * height / width) : std::to_string(height);
  const std::string unit = mm ? "mm" : "";
  s += " xmlns:xlink=\"http://www.w3.org/1999/xlink\" width=\"" + w + unit + "\" height=\"" + h +
       unit + "\" viewBox=\"0 0 " + w + " " + h + "\">\n";
  s += "<rect width=\"" + w + "\" height=\"" + h + "\" fill=\"" + hexColour(fallback) + "\"/>\n";
  if (background.width > 0 && background.height > 0) {
    const ImageRGBA8 small = downscaleBox(background, backgroundScale < 1 ? 1 : backgroundScale);
    s += "<image width=\"" + w + "\" height=\"" + h +
         "\" preserveAspectRatio=\"none\" xlink:href=\"data:image/png;base64,";
    s += base64(encodePngRGBA(small));
    s += "\"/>\n";
  }
  s += std::string("<g transform=\"scale(") + u.scale + ")\" fill-rule=\"evenodd\">\n";
  for (const SvgFill& f : fills) {
    s += "<path fill=\"" + hexColour(f.colour) + "\" d=\"";
    PathData pd(s);
    for (const auto& c : f.contours) {
      if (c.size() < 2) continue;
      pd.moveTo(u.x(c[0].x), u.y(c[0].y));
      for (size_t i = 1; i < c.size(); ++i) pd.lineTo(u.x(c[i].x), u.y(c[i].y));
      pd.close();
    }
    for (const Outline& o : f.outlines) appendOutline(pd, o, u);
    s += "\"/>\n";
  }
  s += "</g>\n</svg>\n";
  return s;
}

}  // namespace wt

// session.cpp - the region abstraction for every surface. See abstract/session.h.
#include "wholetone/abstract/session.h"

#include <algorithm>

#include "wholetone/core/image_io.h"
#include "wholetone/core/stopwatch.h"
#include "wholetone/imgproc/overlay.h"
#include "wholetone/imgproc/resize.h"
#include "wholetone/vector/planar.h"
#include "wholetone/vector/raster.h"

namespace wt {

Status AbstractSession::checkImage(const ImageRGBA8& img, const char* what) const {
  const std::string w = what;
  if (img.width <= 0 || img.height <= 0)
    return invalidArgument(w + ": width and height must be positive");
  const int64_t limit = int64_t(params_.get("max-pixels"));
  if (int64_t(img.width) * img.height > limit)
    return tooLarge(w + ": " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                    " is above the limit of " + std::to_string(limit) + " pixels");
  if (img.pixels.size() != img.size() * 4)
    return invalidArgument(w + ": pixel buffer has " + std::to_string(img.pixels.size()) +
                           " bytes, expected " + std::to_string(img.size() * 4));
  return Status::ok();
}

Status AbstractSession::decodeInto(const uint8_t* bytes, size_t size, const char* what,
                                   ImageRGBA8& out, DecodeNotes& notes) const {
  DecodeNotes n;
  auto img = decodeImage(bytes, size, decodeOptionsFrom(params_), &n);
  if (!img) return Status(img.status().code(), std::string(what) + ": " + img.status().message());
  out = img.take();
  notes = std::move(n);
  return Status::ok();
}

Status AbstractSession::loadImage(const uint8_t* bytes, size_t size) {
  ImageRGBA8 photo;
  DecodeNotes notes;
  WT_RETURN_IF_ERROR(decodeInto(bytes, size, "photo", photo, notes));
  WT_RETURN_IF_ERROR(adoptPhoto(std::move(photo)));
  photoNotes_ = std::move(notes);
  return Status::ok();
}

// The photo, or its working copy under "working-pixels" (resize.h
// workingSize and resizeArea, as threshold/session.cpp makes it).
Status AbstractSession::adoptPhoto(ImageRGBA8 photo) {
  int w = 0, h = 0;
  workingSize(photo.width, photo.height, int64_t(params_.get("working-pixels")), w, h);
  photoWidth_ = photo.width;
  photoHeight_ = photo.height;
  if (w == photo.width && h == photo.height) {
    photo_ = std::move(photo);
    return Status::ok();
  }
  auto work = resizeArea(photo, w, h);
  if (!work) return work.status();
  photo_ = work.take();
  return Status::ok();
}

Status AbstractSession::setWorkingCopy(ImageRGBA8 working, int photoWidth, int photoHeight) {
  WT_RETURN_IF_ERROR(checkImage(working, "photo"));
  if (photoWidth < working.width || photoHeight < working.height)
    return invalidArgument("photo: a working copy of " + std::to_string(working.width) + "x" +
                           std::to_string(working.height) + " cannot stand for a " +
                           std::to_string(photoWidth) + "x" + std::to_string(photoHeight) +
                           " photo");
  photo_ = std::move(working);
  photoWidth_ = photoWidth;
  photoHeight_ = photoHeight;
  photoNotes_ = DecodeNotes();
  return Status::ok();
}
Status AbstractSession::loadReference(const uint8_t* bytes, size_t size) {
  return decodeInto(bytes, size, "reference image", reference_, referenceNotes_);
}
Status AbstractSession::setImage(ImageRGBA8 photo) {
  WT_RETURN_IF_ERROR(checkImage(photo, "photo"));
  WT_RETURN_IF_ERROR(adoptPhoto(std::move(photo)));
  photoNotes_ = DecodeNotes();
  return Status::ok();
}
Status AbstractSession::setReference(ImageRGBA8 reference) {
  WT_RETURN_IF_ERROR(checkImage(reference, "reference image"));
  reference_ = std::move(reference);
  referenceNotes_ = DecodeNotes();
  return Status::ok();
}

Status AbstractSession::setParams(const std::vector<std::pair<std::string, double>>& values) {
  ParamSet next = params_;
  for (const auto& kv : values) WT_RETURN_IF_ERROR(next.set(kv.first, kv.second));
  params_ = next;
  return Status::ok();
}

Status AbstractSession::setParamText(const std::string& name, const std::string& text) {
  ParamSet next = params_;
  WT_RETURN_IF_ERROR(next.setFromString(name, text));
  params_ = next;
  return Status::ok();
}

AbstractStyle AbstractSession::style() const {
  auto s = parseAbstractStyle(params_.getChoice("style"));
  return s ? s.value() : AbstractStyle::Modal;
}

Status AbstractSession::setStyle(AbstractStyle s) {
  return setParamText("style", abstractStyleName(s));
}

// The palette style's k-means palette of the reference ("palette-k"
// colours); an empty palette for the other styles.
Result<PaletteResult> AbstractSession::paletteForRun(double& ms) const {
  ms = 0;
  if (style() != AbstractStyle::Palette) return PaletteResult();
  if (!hasReference()) return invalidArgument("the palette style needs a reference image");
  Stopwatch clock;
  auto p = paletteFromImage(reference_, params_.getInt("palette-k"));
  ms = clock.ms();
  return p;
}

Status AbstractSession::finish(Result<Abstraction> r, AbstractStyle style, double paletteMs) {
  if (!r) return r.status();
  result_ = r.take();
  hasResult_ = true;
  resultStyle_ = style;
  paletteMs_ = paletteMs;
  return Status::ok();
}

// The run, grown here (lanes == nullptr) or from lanes grown elsewhere.
Status AbstractSession::runWith(const GrowthProgress& progress, std::vector<GrownLane>* lanes) {
  if (!hasImage()) return invalidArgument("no photo loaded");
  double ms = 0;
  auto palette = paletteForRun(ms);
  if (!palette) return palette.status();
  const AbstractStyle s = style();
  return finish(lanes ? abstractImageFromLanes(photo_, params_, &s, &palette.value(), *lanes)
                      : abstractImage(photo_, params_, &s, &palette.value(), progress),
                s, ms);
}

Status AbstractSession::run(const GrowthProgress& progress) { return runWith(progress, nullptr); }

Status AbstractSession::runFromLanes(std::vector<GrownLane>& lanes) {
  return runWith(nullptr, &lanes);
}

Result<GrownLane> AbstractSession::growLane(int lane, int lanes,
                                            const GrowthProgress& progress) const {
  if (!hasImage()) return invalidArgument("no photo loaded");
  const AbstractStyle s = style();
  return growAbstractionLane(photo_, params_, lane, lanes, progress, &s);
}

std::vector<uint8_t> AbstractSession::png() const {
  return hasResult_ ? encodePngRGBA(result_.image) : std::vector<uint8_t>();
}

Result<std::string> AbstractSession::svg() const {
  if (!hasResult_) return invalidArgument("nothing to export: no abstraction yet");
  const AbstractStyle s = resultStyle_;
  if (s != AbstractStyle::Rdp && s != AbstractStyle::Fourier)
    return invalidArgument("SVG needs the rdp or fourier style (the shapes are polygons)");
  // The background is smooth: embedding it at 1/sigma of the size loses little.
  const int scale = std::max(1, std::min(8, int(params_.get("background-sigma"))));
  return shapesToSvg(result_.image.width, result_.image.height, result_.shapes, result_.background,
                     Rgb8{255, 255, 255}, scale);
}

namespace {

bool shapesStyle(AbstractStyle s) { return s == AbstractStyle::Rdp || s == AbstractStyle::Fourier; }

}  // namespace

Result<std::vector<uint8_t>> AbstractSession::pngAt(int outW, int outH) const {
  WT_RETURN_IF_ERROR(checkOutputSize(outW, outH));
  if (!hasResult_) return invalidArgument("nothing to export: no abstraction yet");
  const bool aa = params_.getBool("antialias");
  const ImageRGBA8& img = result_.image;
  Result<ImageRGBA8> out = ImageRGBA8();
  if (shapesStyle(resultStyle_)) {
    out = renderShapesAt(img.width, img.height, result_.background, result_.shapes, outW, outH, aa);
  } else {
    auto map = vectorizeColourMap(img, traceOptionsFromParams(params_));
    if (!map) return map.status();
    out = rasterizeColourMap(map.value(), outW, outH, aa);
  }
  if (!out) return out.status();
  return encodePngRGBA(out.value());
}

Result<std::string> AbstractSession::svgAt(int outW, int outH) const {
  WT_RETURN_IF_ERROR(checkOutputSize(outW, outH));
  if (!hasResult_) return invalidArgument("nothing to export: no abstraction yet");
  const ImageRGBA8& img = result_.image;
  const double mm = params_.get("physical-width");
  if (shapesStyle(resultStyle_)) {
    const int scale = std::max(1, std::min(8, int(params_.get("background-sigma"))));
    return shapesToSvgAt(img.width, img.height, result_.shapes, result_.background,
                         Rgb8{255, 255, 255}, scale, outW, outH, mm);
  }
  auto map = vectorizeColourMap(img, traceOptionsFromParams(params_));
  if (!map) return map.status();
  return colourMapSvg(map.value(), outW, outH, img, mm);
}

ImageRGBA8 AbstractSession::regionsOverlay() const {
  ImageRGBA8 img = photo_;
  if (!hasResult_) return img;
  drawBoundaries(img, result_.flat.labels.labels, Rgb8{255, 255, 255}, false);
  std::vector<std::pair<int, int>> seeds;
  for (const auto& s : result_.seeds.seeds) seeds.emplace_back(s.x, s.y);
  drawDots(img, seeds, 1, Rgb8{255, 0, 0});
  return img;
}

Result<std::vector<uint8_t>> AbstractSession::exportPng() const {
  if (!hasResult_) return invalidArgument("nothing to export: no abstraction yet");
  if (!isWorkingCopy()) return png();
  return pngAt(photoWidth_, photoHeight_);
}

Result<std::string> AbstractSession::exportSvg() const {
  if (!isWorkingCopy()) return svg();
  return svgAt(photoWidth_, photoHeight_);
}

}  // namespace wt

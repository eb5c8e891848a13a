// session.cpp - the region abstraction for every surface. See abstract/session.h.
#include "wholetone/abstract/session.h"

#include <algorithm>
#include <cmath>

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

namespace {

// Closeness of a picture to the exact one: the share of pixels of equal RGB
// and the PSNR over the three channels (infinite when equal).
void closeness(const ImageRGBA8& a, const ImageRGBA8& exact, double& equalShare, double& psnr) {
  const size_t n = exact.size();
  if (a.width != exact.width || a.height != exact.height || n == 0) {
    equalShare = 0;
    psnr = 0;
    return;
  }
  size_t equal = 0;
  double se = 0;
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* p = &a.pixels[4 * i];
    const uint8_t* q = &exact.pixels[4 * i];
    const int d0 = p[0] - q[0], d1 = p[1] - q[1], d2 = p[2] - q[2];
    equal += (d0 | d1 | d2) == 0;
    se += double(d0 * d0 + d1 * d1 + d2 * d2);
  }
  equalShare = double(equal) / double(n);
  const double mse = se / (3.0 * double(n));
  psnr = mse > 0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : HUGE_VAL;
}

}  // namespace

Result<ImageRGBA8> AbstractSession::preview(int stage, StagePicture* record) const {
  if (!hasImage()) return invalidArgument("no photo loaded");
  double ms = 0;
  auto palette = paletteForRun(ms);
  if (!palette) return palette.status();
  const AbstractStyle s = style();
  return previewAbstraction(photo_, params_, &s, &palette.value(), stage, record);
}

Status AbstractSession::run(const GrowthProgress& progress, const PictureCallback& onPicture) {
  if (!hasImage()) return invalidArgument("no photo loaded");
  const int n = previewStageCount(params_);
  std::vector<StageRecord> records;
  std::vector<ImageRGBA8> pictures;
  for (int i = 0; i < n; ++i) {
    StageRecord rec;
    auto img = preview(i, &rec.stage);
    if (!img) return img.status();
    pictures.push_back(img.take());
    if (onPicture) {
      rec.stage.image = &pictures.back();
      onPicture(rec.stage);
      rec.stage.image = nullptr;
    }
    records.push_back(rec);
  }
  Stopwatch wall;
  CpuStopwatch cpu;
  WT_RETURN_IF_ERROR(runWith(progress, nullptr));
  StageRecord last;
  last.stage.stage = n;
  last.stage.stages = n + 1;
  last.stage.exact = true;
  last.stage.budget = int64_t(params_.get("growth-budget"));
  last.stage.workWidth = photo_.width;
  last.stage.workHeight = photo_.height;
  last.stage.seeds = result_.seeds.seeds.size() > 0 ? int(result_.seeds.seeds.size()) : 0;
  last.stage.pixelsVisited = result_.regions.visited;
  last.stage.ms = wall.ms();
  last.stage.cpuMs = cpu.ms();
  last.psnr = HUGE_VAL;
  for (size_t i = 0; i < records.size(); ++i)
    closeness(pictures[i], result_.image, records[i].equalShare, records[i].psnr);
  records.push_back(last);
  stages_ = std::move(records);
  if (onPicture) {
    StagePicture p = last.stage;
    p.image = &result_.image;
    onPicture(p);
  }
  return Status::ok();
}

Status AbstractSession::runFromLanes(std::vector<GrownLane>& lanes) {
  WT_RETURN_IF_ERROR(runWith(nullptr, &lanes));
  StageRecord last;
  last.stage.stage = 0;
  last.stage.stages = 1;
  last.stage.workWidth = photo_.width;
  last.stage.workHeight = photo_.height;
  last.stage.seeds = int(result_.seeds.seeds.size());
  last.stage.pixelsVisited = result_.regions.visited;
  last.stage.ms = result_.timings.total;
  last.psnr = HUGE_VAL;
  stages_ = {last};
  return Status::ok();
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

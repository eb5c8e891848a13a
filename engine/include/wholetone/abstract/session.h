// session.h - the region abstraction (GI 2020, "Image Abstraction through
// Overlapping Region Growth") as one object for every surface: the CLI's
// `abstract`, the wasm binding (the page's worker, its lane workers and the
// embedding API) and the tests. It holds the photo, the parameters (registry
// group "regiongrowth", plus "growth-threads" and "max-pixels"), the palette
// style's reference image, and the last result with what is drawn from it
// (PNG, the shapes' SVG, the regions overlay, the report of abstract/report.h).
//
// A run is abstractImage (abstraction.h) on the photo with the parameters:
// run() grows the regions here (lanes on threads natively, one after another
// in wasm); growLane() + runFromLanes() split the same run for hosts that grow
// the lanes elsewhere (the page's lane workers), with the same result. The
// palette is computed from the reference at each palette-style run (k-means
// with "palette-k" colours; its time is reported).
//
// Bad input: every call returns a Status naming the parameter, image or
// lane at fault and leaves the session as it was (a failed run keeps the
// previous result). Image errors are prefixed "photo: " or
// "reference image: ".
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "wholetone/abstract/abstraction.h"
#include "wholetone/core/image.h"
#include "wholetone/core/image_io.h"
#include "wholetone/core/params.h"
#include "wholetone/core/status.h"

namespace wt {

class AbstractSession {
 public:
  // ---- photo and reference ----------------------------------------------------
  // Encoded bytes, decoded with decodeOptionsFrom(params()): the
  // "max-pixels" limit and the EXIF orientation ("orientation").
  // With "working-pixels" > 0 (set it first) a photo above that many pixels
  // is replaced by a working copy, area-averaged as threshold/session.h
  // does, and the exports (exportPng, exportSvg) come at the photo's size.
  Status loadImage(const uint8_t* bytes, size_t size);
  // Decoded RGBA (size checked, the same limit and working copy).
  Status setImage(ImageRGBA8 photo);
  // A working copy made elsewhere (the wasm binding hands over its
  // thresholding session's) of a photo of photoWidth x photoHeight.
  Status setWorkingCopy(ImageRGBA8 working, int photoWidth, int photoHeight);
  bool hasImage() const { return photo_.width > 0; }
  // The image the runs work on: the photo, or its working copy.
  const ImageRGBA8& photo() const { return photo_; }
  // The photo's own size (the exports' size).
  int photoWidth() const { return photoWidth_; }
  int photoHeight() const { return photoHeight_; }
  bool isWorkingCopy() const {
    return photoWidth_ != photo_.width || photoHeight_ != photo_.height;
  }
  // The palette style's reference image, encoded or decoded as above.
  Status loadReference(const uint8_t* bytes, size_t size);
  Status setReference(ImageRGBA8 reference);
  bool hasReference() const { return reference_.width > 0; }
  // What the last loadImage / loadReference noticed (the EXIF orientation
  // and its warning); empty after setImage / setReference.
  const DecodeNotes& photoNotes() const { return photoNotes_; }
  const DecodeNotes& referenceNotes() const { return referenceNotes_; }

  // ---- parameters ------------------------------------------------------------
  // Registry values over the defaults (and earlier values), all or nothing.
  Status setParams(const std::vector<std::pair<std::string, double>>& values);
  Status setParamText(const std::string& name, const std::string& text);
  const ParamSet& params() const { return params_; }
  // The "style" parameter.
  AbstractStyle style() const;
  Status setStyle(AbstractStyle s);

  // ---- runs ------------------------------------------------------------------
  // The whole abstraction; `progress` reports regions grown (lanes.h).
  // Progressive (issue 16; abstraction.h): with "preview-stages" n > 0 the
  // n preview stages run first, each handed to `onPicture` as soon as it is
  // drawn, then the exact run (its picture handed over too, exact = true),
  // which is byte-identical to a run without previews. Every stage's record
  // is kept in stages() with its closeness to the exact picture.
  Status run(const GrowthProgress& progress = nullptr, const PictureCallback& onPicture = nullptr);
  // One preview stage on its own (the page's worker runs them one call
  // each, so a parameter change between two restarts at once); the result is
  // untouched.
  Result<ImageRGBA8> preview(int stage, StagePicture* record = nullptr) const;
  // One lane of the run's region growth, for a worker of its own (the lane's
  // regions traced for the rdp and fourier styles); every lane's result goes
  // to runFromLanes of a session with the same photo and parameters.
  Result<GrownLane> growLane(int lane, int lanes, const GrowthProgress& progress = nullptr) const;
  Status runFromLanes(std::vector<GrownLane>& lanes);

  // ---- the last result -----------------------------------------------------------
  bool hasResult() const { return hasResult_; }
  const Abstraction& result() const { return result_; }
  AbstractStyle resultStyle() const { return resultStyle_; }  // the style the result was drawn in
  double paletteMs() const { return paletteMs_; }
  // The stages of the last run(): previews, then the exact one (a run from
  // lanes has only the exact one). equalShare: share of pixels of equal
  // colour with the exact picture; psnr: dB over RGB against it (infinite
  // when equal).
  struct StageRecord {
    StagePicture stage;  // image unset
    double equalShare = 1, psnr = 0;
  };
  const std::vector<StageRecord>& stages() const { return stages_; }
  // The rendered style as PNG.
  std::vector<uint8_t> png() const;
  // The rdp / fourier shapes as a standalone SVG over the embedded smoothed
  // photo (downscaled by "background-sigma", 1..8); InvalidArgument when the
  // result is of another style, or there is none.
  Result<std::string> svg() const;
  // Exports at outW x outH (issue 15: the photo's full size when the photo
  // here is a working copy of it), always drawn from vectors, never from the
  // result's pixels, and never silently at the result's size: rdp and
  // fourier from their shapes, modal, bw and palette from the planar map of
  // their colour boundaries (styles.h "Exports at an output size",
  // vector/planar.h). Read now: "antialias" (and "alphamax", "opttolerance"
  // for the boundaries of modal, bw and palette). InvalidArgument when
  // there is no result; sizes as vector/raster.h checkOutputSize.
  // The PNG (RGBA) of exactly outW x outH.
  Result<std::vector<uint8_t>> pngAt(int outW, int outH) const;
  // Every style as SVG, in pixels of the out size or, with "physical-width"
  // > 0, in millimetres. At the result's own size without a physical width,
  // rdp and fourier give svg()'s bytes.
  Result<std::string> svgAt(int outW, int outH) const;
  // The downloads: at the photo's size - png() / svg() themselves when the
  // runs work on the photo, pngAt / svgAt of the photo's size when they
  // work on a working copy (every style then has an SVG).
  Result<std::vector<uint8_t>> exportPng() const;
  Result<std::string> exportSvg() const;
  // The photo with the flattened regions' boundaries in white and the seeds
  // as red 3x3 dots.
  ImageRGBA8 regionsOverlay() const;

 private:
  Status decodeInto(const uint8_t* bytes, size_t size, const char* what, ImageRGBA8& out,
                    DecodeNotes& notes) const;
  Status checkImage(const ImageRGBA8& img, const char* what) const;
  Result<PaletteResult> paletteForRun(double& ms) const;
  Status runWith(const GrowthProgress& progress, std::vector<GrownLane>* lanes);
  Status finish(Result<Abstraction> r, AbstractStyle style, double paletteMs);

  Status adoptPhoto(ImageRGBA8 photo);

  ImageRGBA8 photo_, reference_;
  int photoWidth_ = 0, photoHeight_ = 0;
  DecodeNotes photoNotes_, referenceNotes_;
  ParamSet params_;
  Abstraction result_;
  bool hasResult_ = false;
  AbstractStyle resultStyle_ = AbstractStyle::Modal;
  double paletteMs_ = 0;
  std::vector<StageRecord> stages_;
};

}  // namespace wt

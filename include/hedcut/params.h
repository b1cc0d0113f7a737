#pragma once
// Every parameter of the per-frame pipeline, with the paper's defaults (§7.2: d = r = 6,
// five iterations, s_max = 3, q = 3 isophote levels, delta = 1 px) and Kang et al.'s for
// the line drawing. Filled with designated initialisers; never global.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace hedcut {

enum class StripeWindow {
  Split,  // row averages along the local flow, then samples across it: 2(2r+1) samples
  Paper,  // the paper's (2r+1) x (2r+1) oriented window centred on each pixel
};

// What the structure grid is rendered as.
enum class Style {
  Hedcut,  // dots, hatching and feature lines (§6, §3): gray, or ink on paper
  Mosaic,  // tile mosaics (§7.3): a square per grid cell in the input's colour
  Tsp,     // for a pen (SVG, PDF): the dots as one continuous line through their centres,
           // each dot a loop of its size on the way (StippleGen's single-line style)
};

// What flat or near-white regions become (§6 tone, before the primitives).
enum class Background {
  Keep,   // rendered like the rest: a flat grey background is a field of dots
  Paper,  // left white paper, as a hedcut artist leaves it; features inside are still drawn
};

// Tone controls, applied to the luminance before the pipeline.
// How dark tone is hatched (§6.2).
enum class Hatching {
  Cross,  // the paper's: both grid-line families, each of width d (1 - sqrt b)
  Along,  // engraving's: the family along the flow alone, of width d (1 - b)
};

struct ToneParams {
  float contrast = 1.0f;   // l' = 0.5 + contrast (l - 0.5)
  float gamma = 1.0f;      // l' = l^(1 / gamma): above 1 lightens the mid-tones
  // Stretch the luminance between its 0.5 % and 99.5 % points and move the mid-tones
  // toward 0.45 (for low-key footage); in video smoothed over the frames since the last
  // cold start, so it does not flicker.
  bool autoLevels = false;
  Background background = Background::Keep;
};

enum class DotModel {
  AppendixB,  // §6.1 up to s = d/2, the Appendix B approximation above it
  Exact,      // the exact area of a disc clipped by the d x d window, inverted
};

struct EtfParams {
  int radius = 5;        // mu, the neighbourhood radius
  int iterations = 3;    // 2 to 3 in Kang et al.
  int warmIterations = 1;  // video frames, which start from the previous frame's flow
                           // blended in (etf_init.comp#warm, PipelineParams::etfBlend)
  float eta = 1.0f;      // magnitude-weight steepness
};

struct FdogParams {
  float sigmaC = 1.0f;   // DoG across the flow, sigma_s = 1.6 sigma_c
  float rho = 0.99f;     // noise suppression
  float sigmaM = 3.0f;   // Gaussian along the flow
  float tau = 0.99f;     // threshold on 1 + tanh(H), with H on luminance in [0, 1]
  float hysteresis = 0.5f;  // video: lines kept below (1 - this) x the threshold's H, new
                            // ones need (1 + this) x (shaders/fdog_flow.comp)
};

// Tone-adaptive spacing (end of §5.2, §7.2): the stripe window's scale factor follows the
// tone, so darker regions get a denser grid of primitives. The scale is
// min + (max - min) T_d, with T_d the tone map blurred at sigma = d so the spacing changes
// smoothly; the local spacing is scale x d. Both in [0.25, 1]: a scale above 1 would reach
// past the margins the video's masked passes are sized for (refine_common.glsl).
struct AdaptiveSpacing {
  bool enabled = false;
  float minScale = 0.5f;  // at black
  float maxScale = 1.0f;  // at white
};

struct PipelineParams {
  int spacing = 6;               // d, grid spacing in pixels (§5.1)
  int radius = 0;                // r, stripe window radius; 0 means r = d (§5.2)
  int iterations = 5;            // stripe-synthesis passes per pattern (§5.2, §7.2)
  // Stills: stripe-synthesis passes per pattern at half the resolution (spacing d / 2, radius
  // r / 2) first, whose grid becomes the start of fineIterations passes at full resolution
  // in place of `iterations` (not in the paper; docs/method.md §6, grid_fine.comp). The
  // coarse passes organise the t1 start's noise over twice the reach at a quarter of the
  // cost: the bundled photos' grids come out better aligned, flat patches' tone truer, in
  // less time (docs/quality.md, docs/benchmarks.md), so stills take it by default (it was
  // an option while a box-window tone measure, biased by the lattice's phase, read a
  // regular coarse-start lattice as 0.04 off at mid-tone). 0: off. Taken only where
  // coarseStart() holds: d and r even and at least 6 (at d = 4 the coarse period of 2 px
  // cannot hold a stripe), the split window, a fixed spacing. Video frames keep
  // `iterations`: their first frame is the grid every warm frame inherits, measured by the
  // coherence suite as it is.
  int coarseIterations = 5;
  int fineIterations = 2;
  // After synthesis, passes of a phase-preserving 3 x 3 mean of the phases, which removes
  // the match's pixel-scale noise and keeps straight stripes where they are (not in the
  // paper; docs/method.md §6, shaders/phase_smooth.comp). 0: off.
  int phaseSmoothing = 1;
  // Dot-shape enhancement (§6.4), an option in the paper too: each pixel's phases are
  // measured again from the centre of its Voronoi cell of grid intersections (G'), the
  // stripe synthesis is run on them for this many passes per pattern (G''), and the two
  // are blended by the distance from the cell centre (shaders/enhance_*.comp): G' has
  // weight 1 at the centre, falling linearly to 0 at enhanceReach x d from it. The paper
  // leaves the reach open; d/4 keeps G' to the dot cores, since G' renders every cell as
  // a d x d square, which a deformed lattice's cells are not: at d/2 the holes between
  // dark, overlapping dots closed up (docs/quality.md has the figures).
  bool enhanceDots = false;
  int enhanceIterations = 2;
  float enhanceReach = 0.25f;
  AdaptiveSpacing adaptive;
  int isophoteLevels = 3;        // q (§4.1), 0..4; 0 and 1 add no isophotes
  // Hatching where the dot radius exceeds s_max (§6.3). Given relative to the spacing by
  // default, so one setting looks the same at every d: s_max = sMaxRelative x d, the
  // paper's 3 px at d = 6. An absolute sMax (px, >= 0) wins over it.
  float sMax = -1.0f;
  float sMaxRelative = 0.5f;
  // Width of the feature lines: FDoG's sigma_c and sigma_m are multiplied by this; 0 (the
  // default) follows the spacing, d / 6, so lines keep their weight against the grid at
  // every d (Kang et al.'s sigmas at d = 6).
  float lineScale = 0.0f;
  float styleHysteresis = 0.1f;  // video: where the previous frame hatched, hatching goes on
                                 // down to s_max - this (px) (render.comp)
  float delta = 1.0f;            // antialiasing: the pixel footprint square side whose covered share is the ink (§6.1, render.comp)
  float toneSigma = 1.5f;        // Gaussian smoothing of the tone map T (§6)
  // Tone feedback (not in the paper; docs/method.md §7, shaders/tone_fit.comp): rounds of
  // render, compare with the tone map at sigma = d / 2, correct the primitives' sizes.
  // 0: the render as the paper draws it.
  int toneFitRounds = 2;
  float toneFitLimit = 0.25f;    // the most the correction changes a primitive's tone
  int mbaFinestCell = 32;        // finest MBA lattice spacing at most this, pixels (§4.2)
  std::uint32_t seed = 1;        // hash seed for the t1 start
  bool drawLines = true;         // feature lines on top (§3)
  // video: stripe iterations per pattern on the refined part of a warped grid. Three, with
  // the refresh below at 64 frames, rather than four at 128: the stripe passes are the
  // largest part of a warm frame, and the pair jitters no more on the coherence suite and
  // keeps a long clip's lattice at least as regular (docs/coherence.md, "Three refinement
  // iterations").
  int warmIterations = 3;
  // video: the weights of the warped previous field tensor and ETF in each frame's own
  // (where the flow is valid). 0.95 rather than 0.5: on the coherence suite's real clips the
  // heavier blend jitters less, and with the turn below it does not lag a turning picture
  // (docs/coherence.md). It settles more slowly, so a segmented conversion warms each
  // segment up over 16 frames (hedcut plan --warmup).
  float fieldBlend = 0.95f;
  float etfBlend = 0.95f;
  // video: the warped previous field tensor is turned by the flow's local rotation, its curl
  // over ±this many px (warm_merge.comp): bilinear sampling moves a tensor without turning
  // it, and with a heavy blend a turning picture's field lagged (docs/coherence.md). 0: off.
  int fieldTurnReach = 8;
  // video: a 4 x 4 block of the warped grid is synthesised again where its phase-gradient
  // error (off the field's unit normal and tangent) rose by more than this, in phase per
  // pixel over the block, since it was last synthesised; elsewhere the warped grid is kept
  // as it is (shaders/refine_flags.comp). 0 refines everywhere.
  float refineThreshold = 0.15f;
  // video: the match's weight per iteration on blocks flagged only by that rise (their
  // flow valid): below 1 they ease back over a few frames instead of popping, which costs
  // tone on fast motion (docs/coherence.md); 1 = the full match.
  float refineRiseWeight = 0.5f;
  // video: how far past the frame's edge, in spacings d, the warm start continues the
  // previous grid's phases (their local gradient carried on from the edge), so that content
  // entering at an edge slides in under the grid already there instead of being
  // synthesised afresh every frame (shaders/warm_merge.comp). 0: sources outside the
  // frame are disocclusions.
  float edgeReach = 1.0f;
  int refreshPeriod = 64;        // video: each block of a kept grid is synthesised again once
                                 // in this many warm frames (0: never; refine_flags.comp)
  // video: a warm frame's ETF, FDoG line map and feature map are computed again only near
  // the 16 x 16 blocks where the tone map T moved by more than this many grey levels (of
  // 255) at some pixel since they were last computed; the rest keep their results
  // (pipeline/carry_stage.cpp). No feature changed: the MBA is not run again either.
  // 0: every block, every frame.
  float carryTolerance = 2.0f;
  // Output colours, 8-bit RGB: the ink and the paper. Black on white gives 8-bit gray
  // output; any other pair gives colour (stills and video).
  std::array<std::uint8_t, 3> ink{0, 0, 0};
  std::array<std::uint8_t, 3> paper{255, 255, 255};
  // No paper: the picture is the ink alone, for compositing or a plotter's own paper. A
  // PNG gets an alpha channel (the ink's cover, in the ink's colour), an SVG or PDF no
  // paper rectangle. JPEG and video, which hold no transparency, refuse it.
  bool paperNone = false;
  Style style = Style::Hedcut;
  float tileGap = 1.0f;  // mosaic: s, the gap between neighbouring tiles (px); side sqrt(N) - s
  StripeWindow window = StripeWindow::Split;
  DotModel dotModel = DotModel::AppendixB;
  Hatching hatching = Hatching::Cross;
  EtfParams etf;
  FdogParams fdog;
  ToneParams tone;

  bool grayOutput() const {
    return ink == std::array<std::uint8_t, 3>{0, 0, 0} && paper == std::array<std::uint8_t, 3>{255, 255, 255} && !paperNone;
  }
  bool colourOutput() const { return style == Style::Mosaic || !grayOutput() || paperNone; }
  int effectiveRadius() const { return radius > 0 ? radius : spacing; }
  bool coarseStart() const {
    const int r = effectiveRadius();
    return coarseIterations > 0 && spacing % 2 == 0 && r % 2 == 0 && spacing >= 6 && r >= 6 &&
           window == StripeWindow::Split && !adaptive.enabled;
  }
  float effectiveSMax() const { return sMax >= 0.0f ? sMax : sMaxRelative * static_cast<float>(spacing); }
  float effectiveLineScale() const { return lineScale > 0.0f ? lineScale : static_cast<float>(spacing) / 6.0f; }
  // The feature lines' local share of ink is their line map blurred at this sigma (px):
  // a third of the spacing, the scale at which primitives share out the tone (render.comp).
  float lineShadeSigma() const { return static_cast<float>(spacing) / 3.0f; }
  // The tone feedback compares render and tone map at this sigma (px): half the spacing,
  // where the dots blur into tone (a Gaussian of d / 2 leaves under 1 % of the lattice's
  // ripple at period d).
  float toneFitSigma() const { return static_cast<float>(spacing) * 0.5f; }
};

// The range a numeric parameter takes, by its name in PipelineParams ("spacing",
// "tone.gamma"): what validate() checks, and what the command line's option for it takes.
struct ParamRange {
  const char* field;
  double lo, hi;
};
const std::vector<ParamRange>& paramRanges();
// The range of `field`; throws std::out_of_range for a name paramRanges() lacks.
const ParamRange& paramRange(const char* field);

// A parameter that cannot be used: its name (as in paramRanges) and why.
struct ParamError {
  std::string field, reason;
};
// Every parameter out of its range or not finite, and the combinations that cannot go
// together; empty when `p` can be drawn. Pipeline, Stylizer and convertVideo refuse
// parameters that give any (std::invalid_argument, naming the first).
std::vector<ParamError> validate(const PipelineParams& p);

// The spacing that puts `dotsAcross` dots across the shorter side of a width x height
// picture, within the spacings the pipeline takes (2 to 64 px): a 200-px thumbnail and a
// 2048-px scan then both read as hedcuts instead of a few blobs or a photo halftone.
inline int spacingForDotsAcross(int width, int height, int dotsAcross) {
  const int side = width < height ? width : height;
  const int d = static_cast<int>(static_cast<double>(side) / static_cast<double>(dotsAcross) + 0.5);
  return d < 2 ? 2 : (d > 64 ? 64 : d);
}

// The spacing a program gives a picture when none is asked for: max(6, shorter side / 100),
// the paper's d = 6 at its figures' sizes and a hundred dots across a larger picture's
// shorter side, so that a large photo reads as a newspaper hedcut rather than a photo
// halftone of hairlines.
inline int spacingForPicture(int width, int height) {
  const int d = spacingForDotsAcross(width, height, 100);
  return d < 6 ? 6 : d;
}

// The working size: a picture whose spacing d is above `workSpacing` px is drawn from a
// copy scaled by workSpacing / d (area-averaged), its grid, lines and tone found there at
// the spacing the paper's figures use, and its primitives drawn from that grid at the
// output's size (render.comp's output scale: dots, not enlarged pixels). The look is the
// d = 6 look at any size, in a fraction of the work: the frame's passes scale with its
// pixels and their windows with d, so a picture at d = 6k costs about 1 / k^3 of its full
// resolution's (docs/benchmarks.md). workSpacing 0, a spacing at or below it, or the mosaic
// style (which has no scaled render): the picture's own pixels.
inline constexpr int kDefaultWorkSpacing = 6;  // the paper's d (§7.2)
// A working spacing the jobs take: 0, or a spacing the pipeline draws at
// (paramRange("spacing")). Empty when it is; otherwise what it should be, for the error.
std::string workSpacingProblem(int workSpacing);
struct WorkingSize {
  int width = 0, height = 0;  // the pixels the pipeline runs at
  double scale = 1.0;         // working pixels per input pixel, at most 1
  bool reduced() const { return scale < 1.0; }
};
WorkingSize workingSize(const PipelineParams& p, int width, int height, int workSpacing);
// The parameters at the working size: the spacing becomes workSpacing, and the settings
// the user gives in the picture's pixels for the primitives (an explicit window radius,
// an absolute s_max, the style hysteresis, an explicit line scale) are scaled with it, so
// that they keep their size in the output. Pixel settings of the analysis (the tone's and
// the ETF's radii, the MBA's cells) stay in working pixels, where they were tuned at d = 6.
PipelineParams workingParams(const PipelineParams& p, const WorkingSize& w, int workSpacing);

}  // namespace hedcut

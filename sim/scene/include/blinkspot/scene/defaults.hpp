// defaults.hpp: the one home of the simulated 3D module's geometry and of the renderer's and
// the baselines' default parameters. Numbers taken from the seed thesis
// (../shared/seeds/000_15dc9781c47d42f3.txt) cite their section; every other number is a choice
// of ours, documented here and in docs/scene.md.
#pragma once

namespace blinkspot::scene::defaults {

// --- Camera (seed section 4.2.2) ---------------------------------------------------------------
inline constexpr int kCameraWidth = 512;         // pixels
inline constexpr int kCameraHeight = 512;        // pixels
inline constexpr double kCameraFocalMm = 17.4;   // f_c
inline constexpr double kCameraPixelMm = 0.010;  // 10 um square pixels
// --- Projector (seed section 4.2.2: DLP LightCrafter, f_p = 10.4 mm, 608 x 684 mirrors that
// cover about 188 x 106 mm at 340 mm). The mirror pitch is not given; we derive focal lengths in
// pixels from the stated footprint, which gives non-square projector pixels (the LightCrafter's
// diamond array has half-pitch rows): fx = 608 * 340 / 188, fy = 684 * 340 / 106.
inline constexpr int kProjectorWidth = 608;
inline constexpr int kProjectorHeight = 684;
inline constexpr double kProjectorFootprintWidthMm = 188.0;
inline constexpr double kProjectorFootprintHeightMm = 106.0;
inline constexpr double kProjectorFootprintDistanceMm = 340.0;
// --- Module (seed 4.2.2: level plane 340 mm below the module, measurable depth 0..80 mm;
// seed 3.2.2: projector optical centre at (50, 0, 20) mm from the camera's). We put the 50 mm
// baseline along the camera's Y axis so that epipolar lines run along Y_c (seed 4.2.1 (3) a:
// depth moves spots along Y_c, spot columns stay put), and the 20 mm along the optical axis,
// towards the scene. Both optical axes point straight down; the projector's principal point is
// shifted (like the LightCrafter's offset optics) so that its pattern centre lands on the
// camera's image centre on the level plane.
inline constexpr double kModuleHeightMm = 340.0;
inline constexpr double kBaselineMm = 50.0;
inline constexpr double kAxialOffsetMm = 20.0;
inline constexpr double kMaxDepthMm = 80.0;
// --- Sequence (seed 4.3.1: 500 fps) -----------------------------------------------------------
inline constexpr double kFrameRate = 500.0;
inline constexpr int kFrameCount = 60;
// --- Renderer (our choices) ---------------------------------------------------------------------
// Sub-samples per pixel side where a pixel is not uniform (8 x 8 = 64 samples: coverage steps
// of 1/64, far below the 8-bit quantisation of a spot edge).
inline constexpr int kSupersample = 8;
// Sub-samples per side where a pixel straddles a silhouette, depth step or shadow edge and
// each sub-sample is a full ray cast (4 x 4: coverage steps of 1/16 at occlusion boundaries,
// where the seed's own spots split or vanish anyway).
inline constexpr int kEdgeSupersample = 4;
// Radiometry in digital numbers (DN) for albedo 1: the projector's full white and the ambient
// light, chosen so that a lit spot on the albedo-0.8 plane reads about 180 DN and an unlit one
// about 10, well either side of the pipeline's theta_B = 50 (seed 4.3.1).
inline constexpr double kProjectorGainDn = 225.0;
inline constexpr double kAmbientDn = 12.0;
inline constexpr double kNoiseSigmaDn = 1.5;  // read noise, Gaussian
inline constexpr double kBlurSigmaPx = 0.0;   // optional defocus (Gaussian sigma in pixels)
inline constexpr double kPlaneAlbedo = 0.8;
inline constexpr double kObjectAlbedo = 0.8;
// A pixel whose corner rays differ in depth by more than this is treated as straddling a depth
// step and ray cast per sub-sample instead of interpolated (mm).
inline constexpr double kDepthStepMm = 0.5;
// A block whose height span exceeds that but whose 3 x 3 corners lie this close to straight
// lines between their neighbours (mm) is a smooth slope, interpolated like a level block: a
// depth step larger than twice this would show, and the interpolation's height error inside the
// block stays below a quarter of it (12 um, about 0.01 camera pixel of spot shift).
inline constexpr double kSlopeDeviationMm = 0.05;
// Corners of one surface whose shading (albedo x cos x falloff, 1 = full white on albedo 1)
// differs by more than this straddle a crease, where the normal turns abruptly: a height map
// rising steeply from the level plane it shares its surface with. Smooth curvature changes the
// shading across a 4-pixel block by a few hundredths; a crease by far more than this (22 DN).
inline constexpr double kCreaseShade = 0.1;
inline constexpr double kHeightmapCellMm = 0.5;  // procedural shapes' sampling
inline constexpr unsigned kSeed = 1;
// A shadow ray counts as blocked only by a hit more than this short of its target (mm): the
// height-map intersection places hits to well under a micrometre, grazing angles magnify that.
inline constexpr double kShadowEpsMm = 0.05;
// Image-space margin (pixels) around an object's projected bounds when culling rays.
inline constexpr double kCullMarginPx = 2.0;
// --- Built-in scenes (seed 4.3.2-4.3.4) -------------------------------------------------------
inline constexpr double kCuboidWidthMm = 40.0;
inline constexpr double kCuboidLengthMm = 100.0;
inline constexpr double kCuboidHeightMm = 15.6;
inline constexpr double kCuboidObliqueYawDeg = 30.0;  // "placed obliquely": our angle
inline constexpr double kCurvedWidthMm = 105.0;
inline constexpr double kCurvedLengthMm = 150.0;
inline constexpr double kCurvedHeightMm = 24.0;
inline constexpr double kArcRadiusMm = 340.0;
inline constexpr double kArcPeriodS = 2.4;
inline constexpr double kArcHalfAngleDeg = 20.0;  // swing amplitude: our choice
inline constexpr double kArcCuboidTallMm = 16.0;
inline constexpr double kArcCuboidLowMm = 11.0;
inline constexpr double kArcMouldMm = 24.0;
inline constexpr double kArcMouseMm = 35.0;
// Constant-speed runs (seed 4.3.3): the module passes over the cuboid along the camera's X_c.
inline constexpr double kSpeedsMps[] = {0.0, 0.2, 0.4, 0.6, 0.8, 1.0};
// --- Spot layout (seed 4.3.1: 16 x 16 spots, w_L = 4, w_S = 2, D_Xp = 7, D_Yp = 26). As in
// the host's PatternParams (docs/host.md, deviation P1) D is the dark gap between adjacent large
// spots, so the centre pitch is D + 2 w_L + 1 = 16 x 35 projector pixels: about 24 x 26 camera
// pixels on the level plane. MSP uses the same centres with every spot of size w_S.
inline constexpr int kSpotsX = 16;
inline constexpr int kSpotsY = 16;
inline constexpr int kSpotIntervalX = 7;
inline constexpr int kSpotIntervalY = 26;
inline constexpr int kSpotLarge = 4;  // w_L
inline constexpr int kSpotSmall = 2;  // w_S (and MSP's fixed size, seed 4.3.1)
// --- Baselines (seed 4.3.1) --------------------------------------------------------------------
inline constexpr int kGrayBits = 10;                // 10-bit Gray code, 1-pixel code unit
inline constexpr double kGrayThresholdDn = 0;       // 0: half of the white level of the plane
inline constexpr double kColumnTolerancePx = 15.0;  // theta_D
inline constexpr int kThetaB = 50;
inline constexpr double kInaccurateMm = 1.0;  // seed 4.3.3, Fig. 4.14

}  // namespace blinkspot::scene::defaults

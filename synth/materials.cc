#include "synth/materials.h"

#include <algorithm>
#include <cmath>

#include "synth/procedural_texture.h"
#include "synth/world.h"

namespace stereovo {

namespace {

float Clamp01(float v) { return std::min(1.0f, std::max(0.0f, v)); }
float Mix(float a, float b, float t) { return a + (b - a) * t; }

// Open country beyond a road: fields on a rotated lattice of 70 x 40 m, each ploughed or sown
// in rows, a meadow or a wood, from the hash of its cell.
float FieldAlbedo(double x, double z, int64_t i, int64_t j, double p, double q, double fp,
                  uint32_t seed) {
  const float kind = LatticeValue01(i, j, seed + 40);
  const float shade = LatticeValue01(i, j, seed + 41);
  if (kind < 0.22f) {  // a wood: dark crowns, high contrast down to a few metres
    const float crowns = FilteredFbm(x, z, fp, 5.0, 7, 0.75f, seed + 42);
    return Clamp01((0.14f + 0.06f * shade) * (1.0f + 0.7f * crowns));
  }
  const float patches = FilteredFbm(x, z, fp, 12.0, 6, 0.6f, seed + 43);
  if (kind < 0.45f) return Clamp01(0.3f + 0.14f * shade + 0.07f * patches);  // a meadow
  // Crop rows along one of the lattice's axes, 1.5 to 3.5 m apart.
  const double period = 1.5 + 2.0 * LatticeValue01(i, j, seed + 44);
  const float rows = FilteredPulse(kind < 0.72f ? p : q, period, 0.5, fp);
  return Clamp01((0.24f + 0.3f * shade) * (1.0f + 0.15f * (rows - 0.5f)) + 0.06f * patches);
}

// The fields around (x, z), box-filtered across the field borders by the pixel footprint.
float FilteredFieldsAlbedo(double x, double z, double fp, uint32_t seed) {
  constexpr double kAngle = 0.47;  // lattice orientation, radians
  constexpr double kLength = 70.0, kWidth = 40.0;
  const double c = std::cos(kAngle), sn = std::sin(kAngle);
  const double p = c * x + sn * z, q = -sn * x + c * z;
  const double gp = p / kLength, gq = q / kWidth;
  const int64_t i = static_cast<int64_t>(FastFloor(gp)), j = static_cast<int64_t>(FastFloor(gq));
  // Shares of the footprint in the neighbouring fields (it is far smaller than a field).
  auto shares = [](double f, double w, double* lo, double* hi) {
    w = std::max(w, 1e-9);
    *lo = std::clamp((0.5 * w - f) / w, 0.0, 1.0);
    *hi = std::clamp((f + 0.5 * w - 1.0) / w, 0.0, 1.0);
  };
  double p_lo, p_hi, q_lo, q_hi;
  shares(gp - i, fp / kLength, &p_lo, &p_hi);
  shares(gq - j, fp / kWidth, &q_lo, &q_hi);
  const double wp[3] = {p_lo, 1.0 - p_lo - p_hi, p_hi}, wq[3] = {q_lo, 1.0 - q_lo - q_hi, q_hi};
  float v = 0.0f;
  for (int b = 0; b < 3; ++b) {
    for (int a = 0; a < 3; ++a) {
      const double w = wp[a] * wq[b];
      if (w <= 0.0) continue;
      v += static_cast<float>(w) * FieldAlbedo(x, z, i + a - 1, j + b - 1, p, q, fp, seed);
    }
  }
  return v;
}

float CoverAlbedo(GroundCover cover, double x, double z, double fp, uint32_t seed) {
  switch (cover) {
    case GroundCover::kAsphalt:
      // Smooth and fine-grained: nearby asphalt offers few corners, as on a real highway.
      return Clamp01(0.23f + 0.03f * FilteredFbm(x, z, fp, 0.6, 5, 0.6f, seed + 31) +
                     0.025f * ValueNoise2(x / 11.0, z / 11.0, seed + 32));
    case GroundCover::kGrass:
      return Clamp01(0.3f + 0.14f * FilteredFbm(x, z, fp, 0.8, 6, 0.7f, seed + 33) +
                     0.05f * ValueNoise2(x / 6.0, z / 6.0, seed + 34));
    case GroundCover::kFields:
      return FilteredFieldsAlbedo(x, z, fp, seed);
  }
  return 0.3f;
}

// The ground of a scene with cross-sections (the highway): the bands of the nearest road's
// cross-section, box-filtered across their edges, its painted lines, and fields beyond.
float CrossSectionGroundAlbedo(const SyntheticScene& scene, const SurfaceHit& hit, double fp,
                               uint32_t seed) {
  const double x = hit.point.x(), z = hit.point.z();
  double lateral = 0.0, s = 0.0;
  int profile = 0;
  if (!scene.NearestRoad(x, z, &lateral, &s, &profile)) {
    return CoverAlbedo(GroundCover::kFields, x, z, fp, seed);
  }
  const RoadCrossSection& section = scene.cross_sections()[profile];
  float v = 0.0f, covered = 0.0f;
  for (const RoadBand& b : section.bands) {
    const float w = FilteredBox(lateral, b.lateral_lo, b.lateral_hi, fp);
    if (w <= 0.0f) continue;
    v += w * CoverAlbedo(b.cover, x, z, fp, seed);
    covered += w;
  }
  if (covered < 1.0f) v += (1.0f - covered) * CoverAlbedo(GroundCover::kFields, x, z, fp, seed);
  float paint = 0.0f;
  for (const RoadLine& l : section.lines) {
    const float across =
        FilteredBox(lateral, l.lateral - 0.5 * l.width, l.lateral + 0.5 * l.width, fp);
    if (across <= 0.0f) continue;
    paint += across * (l.duty < 1.0 ? FilteredPulse(s, l.period, l.duty, fp) : 1.0f);
  }
  if (paint <= 0.0f) return Clamp01(v);
  const float white = 0.72f + 0.04f * ValueNoise2(x / 0.7, z / 0.7, seed + 35);
  return Clamp01(Mix(v, white, std::min(1.0f, paint)));
}

float GroundAlbedo(const SyntheticScene& scene, const SurfaceHit& hit, double fp, uint32_t seed) {
  if (!scene.cross_sections().empty()) return CrossSectionGroundAlbedo(scene, hit, fp, seed);
  // x, z: the texture's coordinates, the world's; on a repeating street, where a road is near,
  // the road's (the arc length modulo the period, s too, and the lateral offset).
  double x = hit.point.x(), z = hit.point.z();
  double lateral = 1e9, s = 0.0;
  const bool near_road = scene.NearestRoad(x, z, &lateral, &s);
  const double period = scene.ground_texture_period();
  if (period > 0.0 && near_road) {
    s -= period * std::floor(s / period);
    x = s;
    z = lateral;
  }
  const double a = std::abs(lateral);
  // Gravel-like grain (nearly equal octave amplitudes) over mild large patches.
  const float grain = FilteredFbm(x, z, fp, 0.4, 6, 0.9f, seed + 11);
  const float fine = grain;
  if (a < RoadProfile::kCurb) {
    float asphalt = 0.27f + 0.10f * grain + 0.04f * ValueNoise2(x / 7.0, z / 7.0, seed + 13);
    if (a > RoadProfile::kEdgeLine + 0.1) asphalt += 0.03f;
    // Products with a zero box factor skip their pulse (the same value, 0).
    const float lane =
        FilteredBox(a, RoadProfile::kLaneLine - 0.06, RoadProfile::kLaneLine + 0.06, fp);
    const float dashed = lane > 0.0f ? lane * FilteredPulse(s, 8.0, 0.4, fp) : 0.0f;
    const float edge =
        FilteredBox(a, RoadProfile::kEdgeLine - 0.075, RoadProfile::kEdgeLine + 0.075, fp);
    const float mark = std::min(1.0f, dashed + edge) * (0.85f + 0.15f * grain);
    // A dark seam where the parking strip meets the curb.
    const float seam = FilteredBox(a, RoadProfile::kCurb - 0.12, RoadProfile::kCurb, fp);
    return Clamp01(Mix(Mix(asphalt, 0.72f + 0.05f * fine, mark), 0.12f, seam));
  }
  if (a < RoadProfile::kSidewalk) return Clamp01(0.58f + 0.04f * grain + 0.06f * fine);
  if (a < RoadProfile::kSidewalkEnd) {
    const double tile = 0.5;
    const float joint =
        std::max(1.0f - FilteredPulse(s, tile, 0.93, fp), 1.0f - FilteredPulse(a, tile, 0.93, fp));
    const float var = (LatticeValue01(static_cast<int64_t>(FastFloor(s / tile)),
                                      static_cast<int64_t>(FastFloor(a / tile)), seed + 14) -
                       0.5f) *
                      0.14f * DetailWeight(tile, fp);
    return Clamp01((0.46f + var + 0.04f * grain + 0.06f * fine) * (1.0f - 0.45f * joint));
  }
  const float patches = FilteredFbm(x, z, fp, 9.0, 3, 0.5f, seed + 15);
  return Clamp01(0.27f + 0.08f * patches + 0.30f * grain);
}

float FacadeAlbedo(const ScenePrimitive& p, const SurfaceHit& hit, double fp) {
  const double u = hit.uv.x(), h = hit.uv.y();
  if (hit.face == 3 || hit.face == 2) {  // roof (and the never seen bottom)
    return Clamp01(0.22f + 0.06f * FilteredFbm(u, h, fp, 3.0, 6, 0.6f, p.seed));
  }
  float wall = p.albedo * (1.0f + 0.22f * FilteredFbm(u, h, fp, 3.0, 7, 0.85f, p.seed));
  // Terms whose weight is exactly 0 are skipped below: Mix(v, x, 0) == v and x * 0 == 0 for the
  // finite values here, so the result is the same as evaluating everything.
  const double brick_row = 0.075;
  const float brick_weight = DetailWeight(brick_row, fp);
  if (p.seed % 2 == 0 && brick_weight > 0.0f) {  // brick
    const double shift = (static_cast<int64_t>(FastFloor(h / brick_row)) & 1) ? 0.125 : 0.0;
    const float mortar = std::max(1.0f - FilteredPulse(h, brick_row, 0.85, fp),
                                  1.0f - FilteredPulse(u + shift, 0.25, 0.92, fp));
    wall *= 1.0f - 0.3f * mortar * brick_weight;
  }
  const double spacing = std::max(1.5f, p.param0);
  const double floor_h = std::max(2.5f, p.param1);
  const double height = 2.0 * p.half.y() - 1.0;  // above the ground (1 m is buried)
  const double hg = h - 1.0;
  const double uc = u + 0.25 * spacing;
  const float in_band = FilteredBox(hg, floor_h, height - 0.9, fp);
  const float index_var =
      LatticeValue01(static_cast<int64_t>(FastFloor(uc / spacing)),
                     static_cast<int64_t>(FastFloor((hg - 0.9) / floor_h)), p.seed + 2);
  float v = wall;
  if (in_band > 0.0f) {
    const float col = FilteredPulse(uc, spacing, 0.5, fp);
    const float row = FilteredPulse(hg - 0.9, floor_h, 1.5 / floor_h, fp);
    const float window = col * row * in_band;
    const float sill = col * FilteredPulse(hg - 0.78, floor_h, 0.12 / floor_h, fp) * in_band;
    // A light frame around each window.
    const float frame = FilteredPulse(uc + 0.12, spacing, 0.5 + 0.24 / spacing, fp) *
                        FilteredPulse(hg - 0.78, floor_h, (1.5 + 0.24) / floor_h, fp) * in_band;
    v = Mix(v, 0.8f, 0.8f * frame);
    if (window > 0.0f) {
      const float glass = 0.1f + 0.28f * (Mix(0.5f, index_var, DetailWeight(spacing, fp))) +
                          0.06f * ValueNoise2(u / 2.0, h / 2.0, p.seed + 3);
      v = Mix(v, glass, window);
    }
    // A storey band under each row of windows.
    v = Mix(v, 0.75f * p.albedo,
            0.8f * FilteredPulse(hg - 0.2, floor_h, 0.2 / floor_h, fp) * in_band);
    v = Mix(v, 0.85f, 0.7f * sill);
  }
  // Ground floor: doors and shop windows.
  const float shop_band = FilteredBox(hg, 0.05, floor_h - 0.5, fp);
  if (shop_band > 0.0f) {
    const float shop = FilteredPulse(uc, 2.0 * spacing, 0.45, fp) * shop_band;
    v = Mix(v, 0.12f + 0.1f * index_var, shop);
  }
  // A cornice under the roof line.
  v = Mix(v, 0.6f * p.albedo, FilteredBox(hg, height - 0.5, height, fp));
  return Clamp01(v);
}

// A sign board: a white border and rows of white lettering on the board's colour (albedo) on
// its face 1; grey metal elsewhere.
float SignAlbedo(const ScenePrimitive& p, const SurfaceHit& hit, double fp) {
  if (hit.face != 1) {
    return Clamp01(0.4f + 0.03f * FilteredFbm(hit.uv.x(), hit.uv.y(), fp, 1.0, 3, 0.5f, p.seed));
  }
  const double width = 2.0 * p.half.z(), height = 2.0 * p.half.y();
  const double u = hit.uv.x() - 311.0 + p.half.z();  // 0 .. width across the face
  const double h = height - hit.uv.y();              // 0 .. height from the top
  const float inside =
      FilteredBox(u, 0.12, width - 0.12, fp) * FilteredBox(h, 0.12, height - 0.12, fp);
  // Lines of 0.4 m letters 0.25 m apart, letters 0.24 m wide on a 0.3 m pitch, each a 3 x 5
  // block pattern that fades to its mean coverage where the blocks are not resolved.
  const double line = 0.65, letter = 0.3;
  const float text_band =
      FilteredBox(u, 0.35, width - 0.35, fp) * FilteredBox(h, 0.3, height - 0.3, fp);
  float ink = 0.0f;
  if (text_band > 0.0f) {
    const double hl = h - 0.3;
    const float in_line = FilteredPulse(hl, line, 0.4 / line, fp);
    const float in_letter = FilteredPulse(u, letter, 0.8, fp);
    const int64_t row = static_cast<int64_t>(FastFloor(hl / line));
    const int64_t col = static_cast<int64_t>(FastFloor(u / letter));
    const bool word = LatticeValue01(col / 4, row, p.seed + 7) > 0.2f;  // gaps between words
    const int64_t bx = static_cast<int64_t>(FastFloor(u / (letter * 0.8 / 3.0)));
    const int64_t by = static_cast<int64_t>(FastFloor(hl / (0.4 / 5.0)));
    const float block = LatticeValue01(bx, by, p.seed + 8) > 0.45f ? 1.0f : 0.0f;
    const float detail = DetailWeight(0.08, fp);
    ink = word ? text_band * in_line * in_letter * Mix(0.55f, block, detail) : 0.0f;
  }
  const float white = std::max(1.0f - inside, ink);
  return Clamp01(Mix(p.albedo, 0.85f, white));
}

}  // namespace

float SurfaceAlbedo(const SyntheticScene& scene, const ScenePrimitive* prim, const SurfaceHit& hit,
                    double fp, uint32_t world_seed) {
  if (prim == nullptr) return GroundAlbedo(scene, hit, fp, world_seed);
  const ScenePrimitive& p = *prim;
  const double u = hit.uv.x(), h = hit.uv.y();
  switch (p.material) {
    case Material::kGround:
      return GroundAlbedo(scene, hit, fp, world_seed);
    case Material::kFacade:
      return FacadeAlbedo(p, hit, fp);
    case Material::kCarBody: {
      if (hit.face == 3) return Clamp01(p.albedo * 1.05f);
      float v = p.albedo * (1.0f + 0.04f * FilteredFbm(u, h, fp, 1.0, 4, 0.5f, p.seed));
      v = Mix(v, 0.05f, FilteredBox(h, 0.0, 0.35, fp));        // wheels and shadow
      v = Mix(v, 0.2f, 0.6f * FilteredBox(h, 0.55, 0.6, fp));  // trim line
      v = Mix(v, 0.9f, FilteredBox(h, 0.65, 0.8, fp) * FilteredBox(std::abs(u), 2.0, 2.4, fp));
      return Clamp01(v);
    }
    case Material::kCarGlass: {
      if (hit.face == 3) return Clamp01(p.albedo);
      const float pillar = 1.0f - FilteredPulse(u + 0.1, 1.1, 0.85, fp);
      const float glass = 0.08f + 0.12f * (0.5f + 0.5f * ValueNoise2(u / 0.7, h / 0.4, p.seed));
      return Clamp01(Mix(glass, p.albedo, std::max(pillar, FilteredBox(h, 0.0, 0.1, fp))));
    }
    case Material::kWall: {
      if (hit.face == 3) return Clamp01(0.7f * p.albedo);
      const float panel = 1.0f - FilteredPulse(u, 2.0, 0.96, fp);
      return Clamp01(p.albedo * (1.0f + 0.18f * FilteredFbm(u, h, fp, 2.0, 7, 0.6f, p.seed)) *
                     (1.0f - 0.4f * panel));
    }
    case Material::kBark:
      return Clamp01(p.albedo *
                     (1.0f + 0.5f * FilteredFbm(u * 6.0, h * 0.6, fp * 6.0, 1.0, 5, 0.6f, p.seed)));
    case Material::kFoliage: {
      const Eigen::Vector3d q =
          p.param0 != 0.0f ? Eigen::Vector3d(hit.point - p.center) : hit.point;
      // Leaf clusters: high-contrast noise with nearly equal octave amplitudes; with fewer
      // octaves at distance its contrast drops towards the canopy's mean.
      const float n = FilteredFbm(q.x() + q.z(), q.y(), fp, 0.9, 6, 0.85f, p.seed) +
                      0.6f * FilteredFbm(q.z() - q.x(), 1.3 * q.y(), fp, 0.5, 5, 0.85f, p.seed + 5);
      return Clamp01(p.albedo * (1.0f + 1.1f * n));
    }
    case Material::kMetal:
      return Clamp01(p.albedo * (1.0f + 0.08f * FilteredFbm(u, h, fp, 1.0, 4, 0.5f, p.seed)));
    case Material::kTestPattern:
      return Clamp01(0.5f + 0.4f * FilteredFbm(u, h, fp, 1.0, 9, 0.72f, p.seed));
    case Material::kSign:
      return SignAlbedo(p, hit, fp);
  }
  return p.albedo;
}

float SunShading(const Eigen::Vector3d& n) {
  // Unit vector towards the sun: (0.35, -0.85, 0.4) normalised.
  constexpr double kInvNorm = 0.99750934;  // 1 / |(0.35, -0.85, 0.4)|
  const double sun = std::max(0.0, (0.35 * n.x() - 0.85 * n.y() + 0.4 * n.z()) * kInvNorm);
  const double sky = 0.5 + 0.5 * std::max(0.0, -n.y());
  return static_cast<float>(0.32 + 0.18 * sky + 0.62 * sun);
}

float BackgroundRadiance(const Eigen::Vector3d& dir, double angular_fp, uint32_t seed) {
  const double el = std::asin(std::clamp(-dir.y(), -1.0, 1.0));
  constexpr double kHillMax = 0.034, kBlockMax = 0.008 + 0.05 * 0.55;
  if (el < std::max(kHillMax, kBlockMax)) {
    const double az = std::atan2(dir.x(), dir.z());
    // Distant hills: a smooth silhouette seamless in azimuth.
    const double k = 5.0;
    const float hill_noise =
        FilteredFbm(std::cos(az) * k, std::sin(az) * k, angular_fp * k, 1.0, 5, 0.55f, seed + 21);
    const double hill = 0.012 + (kHillMax - 0.012) * std::clamp(0.5 + 0.5 * hill_noise, 0.0, 1.0);
    // A distant skyline of blocks.
    const double bin = 0.011;
    const int64_t idx = static_cast<int64_t>(FastFloor(az / bin));
    const float b = LatticeValue01(idx, 3, seed + 22);
    const double block = b > 0.45 ? 0.008 + 0.05 * (b - 0.45) : 0.0;
    if (el < std::max(hill, block)) {
      const double scale = 1.0 / 0.002;  // texture unit: 2 mrad
      const float tex =
          FilteredFbm(az * scale, el * scale, angular_fp * scale, 8.0, 6, 0.6f, seed + 23);
      if (el < block) {
        const float win =
            FilteredPulse(el, 0.0035, 0.5, angular_fp) * FilteredPulse(az, 0.0025, 0.5, angular_fp);
        return Clamp01(0.42f + 0.2f * (LatticeValue01(idx, 4, seed + 22) - 0.5f) - 0.08f * win +
                       0.05f * tex);
      }
      return Clamp01(0.46f + 0.09f * tex);
    }
  }
  const double up = std::max(-dir.y(), 0.0);
  float sky = static_cast<float>(0.62 + 0.22 * std::exp(-up * 6.0));
  const double w = 1.0 / (up + 0.06);
  const float c =
      FilteredFbm(dir.x() * w, dir.z() * w, angular_fp * w * w, 2.0, 5, 0.55f, seed + 24);
  const float cloud = Clamp01((c - 0.05f) * 1.6f);
  sky = Mix(sky, 0.97f, 0.7f * cloud);
  return sky;
}

}  // namespace stereovo

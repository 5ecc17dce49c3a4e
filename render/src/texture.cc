#include "asv/render/texture.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "asv/core/check.h"
#include "asv/core/random.h"

namespace asv::render {

namespace {

// Quintic fade (Perlin 2002): C2-continuous value-noise interpolation.
inline float Fade(float t) { return t * t * t * (t * (t * 6.f - 15.f) + 10.f); }

// Adds amp * periodic value noise with `period` lattice cells across the tile
// to `out` (size x size floats). Lattice values are uniform in [-1, 1].
void AddValueNoise(int size, int period, float amp, RandomStream& rng, std::vector<float>* out) {
  std::vector<float> lattice(static_cast<size_t>(period) * period);
  for (float& v : lattice) v = static_cast<float>(rng.Uniform(-1.0, 1.0));
  const float cell = static_cast<float>(size) / static_cast<float>(period);
  std::vector<int> i0(size), i1(size);
  std::vector<float> f(size);
  for (int x = 0; x < size; ++x) {
    const float g = (static_cast<float>(x) + 0.5f) / cell;
    const int i = static_cast<int>(std::floor(g));
    i0[x] = i % period;
    i1[x] = (i + 1) % period;
    f[x] = Fade(g - static_cast<float>(i));
  }
  // Interpolate every lattice row along x once, then blend rows along y.
  std::vector<float> rows(static_cast<size_t>(period) * size);
  for (int j = 0; j < period; ++j) {
    const float* l = &lattice[static_cast<size_t>(j) * period];
    float* r = &rows[static_cast<size_t>(j) * size];
    for (int x = 0; x < size; ++x) r[x] = l[i0[x]] + (l[i1[x]] - l[i0[x]]) * f[x];
  }
  for (int y = 0; y < size; ++y) {
    const float* a = &rows[static_cast<size_t>(i0[y]) * size];
    const float* b = &rows[static_cast<size_t>(i1[y]) * size];
    const float fy = f[y];
    float* row = &(*out)[static_cast<size_t>(y) * size];
    for (int x = 0; x < size; ++x) row[x] += amp * (a[x] + (b[x] - a[x]) * fy);
  }
}

// Fractal sum of value noise from `first_period` lattice cells per tile up to
// size / 2, each octave's amplitude `gain` times the previous one.
std::vector<float> Fbm(int size, int first_period, float gain, RandomStream& rng) {
  std::vector<float> v(static_cast<size_t>(size) * size, 0.f);
  float amp = 1.f;
  for (int p = first_period; p <= size / 2; p *= 2) {
    AddValueNoise(size, p, amp, rng, &v);
    amp *= gain;
  }
  return v;
}

// Rescales to the given mean and standard deviation.
void Normalize(std::vector<float>* v, float mean, float stddev) {
  double s = 0, s2 = 0;
  for (float x : *v) {
    s += x;
    s2 += static_cast<double>(x) * x;
  }
  const double n = static_cast<double>(v->size());
  const double m = s / n;
  const double sd = std::sqrt(std::max(s2 / n - m * m, 1e-12));
  for (float& x : *v) x = static_cast<float>((x - m) / sd * stddev + mean);
}

// Periodic difference: the signed distance from a to b on a circle of length n.
inline float WrapDelta(float a, float b, float n) {
  float d = a - b;
  d -= n * std::round(d / n);
  return d;
}

// Draws dark or bright round spots (radius in texels) that wrap around the tile.
void AddSpots(int size, int count, float r_min, float r_max, float delta, RandomStream& rng,
              std::vector<float>* v) {
  const float n = static_cast<float>(size);
  for (int k = 0; k < count; ++k) {
    const float cx = static_cast<float>(rng.Uniform(0, n));
    const float cy = static_cast<float>(rng.Uniform(0, n));
    const float r = static_cast<float>(rng.Uniform(r_min, r_max));
    const float d = delta * static_cast<float>(rng.Uniform(0.5, 1.0));
    const int ri = static_cast<int>(std::ceil(r)) + 1;
    for (int dy = -ri; dy <= ri; ++dy) {
      for (int dx = -ri; dx <= ri; ++dx) {
        const int x = ((static_cast<int>(cx) + dx) % size + size) % size;
        const int y = ((static_cast<int>(cy) + dy) % size + size) % size;
        const float ex = WrapDelta(static_cast<float>(x) + 0.5f, cx, n);
        const float ey = WrapDelta(static_cast<float>(y) + 0.5f, cy, n);
        const float t = std::sqrt(ex * ex + ey * ey) / r;
        if (t < 1.f) (*v)[static_cast<size_t>(y) * size + x] += d * (1.f - t * t);
      }
    }
  }
}

// Draws thin straight scratches of the given length (texels) that wrap around.
void AddScratches(int size, int count, float len_min, float len_max, float delta, RandomStream& rng,
                  std::vector<float>* v) {
  for (int k = 0; k < count; ++k) {
    const double x0 = rng.Uniform(0, size), y0 = rng.Uniform(0, size);
    const double a = rng.Uniform(0, M_PI);
    const double len = rng.Uniform(len_min, len_max);
    const float d = delta * static_cast<float>(rng.Uniform(0.5, 1.0));
    for (double s = 0; s < len; s += 0.5) {
      const int x = ((static_cast<int>(std::floor(x0 + s * std::cos(a)))) % size + size) % size;
      const int y = ((static_cast<int>(std::floor(y0 + s * std::sin(a)))) % size + size) % size;
      (*v)[static_cast<size_t>(y) * size + x] = std::max((*v)[static_cast<size_t>(y) * size + x] + d, 0.f);
    }
  }
}

std::vector<float> Concrete(int size, RandomStream& rng) {
  std::vector<float> v = Fbm(size, 4, 0.72f, rng);
  Normalize(&v, 0.66f, 0.13f);
  // Air pores: small dark pits at several sizes, visible from near and far.
  AddSpots(size, size / 2, 1.0f, 2.5f, -0.35f, rng, &v);
  AddSpots(size, size / 16, 3.0f, 7.0f, -0.25f, rng, &v);
  AddSpots(size, size / 64, 10.0f, 30.0f, 0.12f, rng, &v);
  return v;
}

std::vector<float> Brick(int size, RandomStream& rng) {
  // 12 courses of 4 bricks per tile (a 1 m tile gives 0.25 x 0.083 m bricks),
  // alternate courses offset by half a brick, 1/80 tile mortar joints.
  constexpr int kRows = 12, kCols = 4;
  std::vector<float> shade(kRows * kCols);
  for (float& s : shade) s = static_cast<float>(rng.Uniform(-0.14, 0.14));
  std::vector<float> fine = Fbm(size, 16, 0.8f, rng);
  Normalize(&fine, 0.f, 0.07f);
  std::vector<float> coarse = Fbm(size, 2, 0.6f, rng);
  Normalize(&coarse, 0.f, 0.05f);
  std::vector<float> v(static_cast<size_t>(size) * size);
  const float row_h = static_cast<float>(size) / kRows, col_w = static_cast<float>(size) / kCols;
  const float joint = static_cast<float>(size) / 80.f;
  for (int y = 0; y < size; ++y) {
    const float fy = static_cast<float>(y) + 0.5f;
    const int row = std::min(static_cast<int>(fy / row_h), kRows - 1);
    const float in_row = fy - row * row_h;
    for (int x = 0; x < size; ++x) {
      float fx = static_cast<float>(x) + 0.5f + (row % 2 ? 0.5f * col_w : 0.f);
      if (fx >= size) fx -= static_cast<float>(size);
      const int col = std::min(static_cast<int>(fx / col_w), kCols - 1);
      const float in_col = fx - col * col_w;
      const float edge = std::min({in_row, row_h - in_row, in_col, col_w - in_col});
      const size_t i = static_cast<size_t>(y) * size + x;
      if (edge < 0.5f * joint) {
        v[i] = 0.9f + 0.6f * fine[i];  // mortar: light and grainy
      } else {
        // Rounded brick edges darken slightly towards the joint.
        const float bevel = std::min(1.f, (edge - 0.5f * joint) / joint);
        v[i] = 0.55f + shade[row * kCols + col] + fine[i] + coarse[i] - 0.08f * (1.f - bevel);
      }
    }
  }
  AddSpots(size, size / 8, 1.0f, 3.0f, -0.25f, rng, &v);
  return v;
}

std::vector<float> Rust(int size, RandomStream& rng) {
  std::vector<float> blotch = Fbm(size, 4, 0.65f, rng);
  Normalize(&blotch, 0.f, 1.f);
  std::vector<float> grain = Fbm(size, 32, 0.85f, rng);
  Normalize(&grain, 0.f, 0.08f);
  std::vector<float> v(blotch.size());
  for (size_t i = 0; i < v.size(); ++i) {
    // Two tones (sound metal / flaking rust) with a soft transition.
    const float m = 1.f / (1.f + std::exp(-4.f * (blotch[i] - 0.2f)));
    v[i] = 0.78f - 0.38f * m + grain[i] * (1.f + m);
  }
  AddSpots(size, size / 4, 1.0f, 4.0f, -0.3f, rng, &v);
  AddSpots(size, size / 32, 4.0f, 12.0f, 0.15f, rng, &v);
  return v;
}

std::vector<float> PaintedMetal(int size, RandomStream& rng) {
  std::vector<float> v = Fbm(size, 4, 0.6f, rng);
  Normalize(&v, 0.72f, 0.08f);
  // Panels: 2 x 2 per tile with dark seams and a rivet row beside each seam.
  const int panel = size / 2;
  const float seam = std::max(1.f, static_cast<float>(size) / 256.f);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const float dx = std::min(static_cast<float>(x % panel) + 0.5f, panel - static_cast<float>(x % panel) - 0.5f);
      const float dy = std::min(static_cast<float>(y % panel) + 0.5f, panel - static_cast<float>(y % panel) - 0.5f);
      if (std::min(dx, dy) < seam) v[static_cast<size_t>(y) * size + x] -= 0.4f;
    }
  }
  const int rivets = 16;  // per panel edge
  const float pitch = static_cast<float>(panel) / rivets;
  const float inset = static_cast<float>(size) / 64.f;
  const float r = std::max(1.5f, static_cast<float>(size) / 256.f);
  std::vector<float> rv(v.size(), 0.f);
  for (int py = 0; py < 2; ++py) {
    for (int px = 0; px < 2; ++px) {
      for (int k = 0; k < rivets; ++k) {
        const float t = (static_cast<float>(k) + 0.5f) * pitch;
        const float x0 = static_cast<float>(px * panel), y0 = static_cast<float>(py * panel);
        const float pts[4][2] = {{x0 + t, y0 + inset}, {x0 + inset, y0 + t},
                                 {x0 + t, y0 + panel - inset}, {x0 + panel - inset, y0 + t}};
        for (const auto& p : pts) {
          const int ri = static_cast<int>(std::ceil(r)) + 1;
          for (int dy = -ri; dy <= ri; ++dy) {
            for (int dx = -ri; dx <= ri; ++dx) {
              const int x = (static_cast<int>(p[0]) + dx + size) % size;
              const int y = (static_cast<int>(p[1]) + dy + size) % size;
              const float ex = static_cast<float>(x) + 0.5f - p[0], ey = static_cast<float>(y) + 0.5f - p[1];
              const float q = std::sqrt(ex * ex + ey * ey) / r;
              // Lit on the upper-left, shadowed lower-right: a dome.
              if (q < 1.f) rv[static_cast<size_t>(y) * size + x] = 0.25f * (-(ex + ey) / (r * 1.4f));
            }
          }
        }
      }
    }
  }
  for (size_t i = 0; i < v.size(); ++i) v[i] += rv[i];
  // Chipped paint (darker primer showing through) and scratches.
  std::vector<float> chip = Fbm(size, 8, 0.7f, rng);
  Normalize(&chip, 0.f, 1.f);
  for (size_t i = 0; i < v.size(); ++i) {
    if (chip[i] > 1.7f) v[i] -= 0.3f;
  }
  AddSpots(size, size / 8, 1.0f, 3.0f, -0.25f, rng, &v);
  AddScratches(size, size / 16, 8.f, static_cast<float>(size) / 6.f, 0.18f, rng, &v);
  AddScratches(size, size / 32, 8.f, static_cast<float>(size) / 6.f, -0.18f, rng, &v);
  return v;
}

std::vector<float> Noise(int size, RandomStream& rng) {
  // Equal energy per octave: strong detail at every scale.
  std::vector<float> v = Fbm(size, 4, 0.85f, rng);
  Normalize(&v, 0.6f, 0.2f);
  return v;
}

}  // namespace

const char* MaterialKindName(MaterialKind kind) {
  switch (kind) {
    case MaterialKind::kConcrete: return "concrete";
    case MaterialKind::kBrick: return "brick";
    case MaterialKind::kRust: return "rust";
    case MaterialKind::kPaintedMetal: return "painted_metal";
    case MaterialKind::kNoise: return "noise";
    case MaterialKind::kSolid: return "solid";
  }
  return "unknown";
}

cv::Mat GenerateMaterialTexture(MaterialKind kind, std::uint64_t seed, int size) {
  ASV_CHECK(size >= 16 && (size & (size - 1)) == 0, "texture size must be a power of two >= 16");
  if (kind == MaterialKind::kSolid) return cv::Mat(size, size, CV_8UC1, cv::Scalar(255));
  RandomStream rng(seed);
  std::vector<float> v;
  switch (kind) {
    case MaterialKind::kConcrete: v = Concrete(size, rng); break;
    case MaterialKind::kBrick: v = Brick(size, rng); break;
    case MaterialKind::kRust: v = Rust(size, rng); break;
    case MaterialKind::kPaintedMetal: v = PaintedMetal(size, rng); break;
    case MaterialKind::kNoise: v = Noise(size, rng); break;
    case MaterialKind::kSolid: break;
  }
  cv::Mat out(size, size, CV_8UC1);
  for (int y = 0; y < size; ++y) {
    auto* row = out.ptr<unsigned char>(y);
    for (int x = 0; x < size; ++x) {
      const float t = v[static_cast<size_t>(y) * size + x];
      row[x] = static_cast<unsigned char>(std::clamp(std::lround(t * 255.f), 0L, 255L));
    }
  }
  return out;
}

}  // namespace asv::render

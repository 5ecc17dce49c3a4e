// Procedural, seamlessly tiling grayscale textures for the scene materials
// (concrete, brick, rust, painted metal, noise). One tile
// covers `Material::texture_scale_m` metres of surface; the renderer repeats it
// and filters it bilinearly in the nearest level of its mipmap chain (a
// trilinear blend of two levels costs llvmpipe half again the fragment time).
//
// Every texture carries detail at all octaves from the tile size down to two
// texels, so that features can be tracked both from far away (coarse octaves
// survive minification) and close up (fine octaves). All randomness comes from
// the seed: the same (kind, seed, size) gives the same bytes.
#pragma once

#include <cstdint>

#include <opencv2/core/mat.hpp>

#include "asv/core/scenario.h"

namespace asv::render {

// A size x size CV_8UC1 tile (size a power of two, >= 16) that wraps around in
// both directions without a seam. Values are reflectance in 1/255: the
// renderer multiplies them by the material colour's luminance and the light.
// kSolid gives a constant 255 tile.
cv::Mat GenerateMaterialTexture(MaterialKind kind, std::uint64_t seed, int size);

// The lowercase YAML name of a material kind ("painted_metal").
const char* MaterialKindName(MaterialKind kind);

}  // namespace asv::render

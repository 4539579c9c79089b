#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "synth/scene.h"

namespace stereovo {

// Procedural appearance of the synthetic world. Textures are evaluated in world (surface)
// coordinates and low-pass filtered by the pixel footprint (metres per pixel at the hit), so
// both cameras see the same surface pattern and distant surfaces do not alias.

// Reflectance in [0, 1] of `prim` (nullptr for the ground) at the hit.
float SurfaceAlbedo(const SyntheticScene& scene, const ScenePrimitive* prim, const SurfaceHit& hit,
                    double footprint, uint32_t world_seed);

// Lambertian shading under a fixed sun plus sky ambient; multiplies the albedo.
float SunShading(const Eigen::Vector3d& normal);

// Radiance of the far background (sky with clouds, distant skyline and hills) along the unit
// world direction `dir`; `angular_footprint` is the pixel size in radians (1 / focal length).
float BackgroundRadiance(const Eigen::Vector3d& dir, double angular_footprint, uint32_t world_seed);

}  // namespace stereovo

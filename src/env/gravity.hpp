#pragma once

#include <Eigen/Core>

#include "frames/earth.hpp"

namespace rocket6::env {

/// Gravitational acceleration (no centrifugal term) at position r (Earth-centred, m), in the same
/// axes as r. Valid in I as well as E because the J2 field is symmetric about the common z axis.
/// J2 form: Vallado, Fundamentals of Astrodynamics and Applications, 4th ed., eq. 8-30:
///   g = -GM r / |r|^3 * [1 + 1.5 J2 (a/|r|)^2 (1 - 5 z^2/|r|^2)] for x and y,
///   g_z = -GM z / |r|^3 * [1 + 1.5 J2 (a/|r|)^2 (3 - 5 z^2/|r|^2)].
Eigen::Vector3d Gravitation(const Eigen::Vector3d& r, const frames::EarthParams& earth);

/// The original's cad_grav84: the same J2 field with its north (along-meridian) component
/// reversed, so that it points to the pole instead of the equator (its g1 = -3 sqrt5 C20 ...
/// with C20 < 0; docs/deviations.md 37). The radial component is the J2 field's.
Eigen::Vector3d GravitationOriginalNorthSign(const Eigen::Vector3d& r,
                                             const frames::EarthParams& earth);

}  // namespace rocket6::env

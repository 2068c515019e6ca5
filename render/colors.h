// The colours of the reference's render() (Gymnasium bipedal_walker.py), as
// it assigns them in _generate_terrain, _generate_clouds and reset(), plus the
// overlay's text colour. The scene draws with these and the GIF palette holds
// each of them exactly.
#pragma once

#include <array>

#include "render/image.h"

namespace strider::render::colors {

inline constexpr Rgb kSky{215, 215, 255};
inline constexpr Rgb kCloud{255, 255, 255};
inline constexpr Rgb kTerrainFill{102, 153, 76};     // terrain_poly
inline constexpr Rgb kTerrainEdgeEven{76, 255, 76};  // ground edge i, i even
inline constexpr Rgb kTerrainEdgeOdd{76, 204, 76};   // ground edge i, i odd
inline constexpr Rgb kObstacleFill{255, 255, 255};   // stumps, stairs, pit walls
inline constexpr Rgb kObstacleOutline{153, 153, 153};
inline constexpr Rgb kHullFill{127, 51, 229};
inline constexpr Rgb kHullOutline{76, 76, 127};
// Legs: color1 = (153 - 25i, 76 - 25i, 127 - 25i), color2 = (102 - 25i, 51 - 25i,
// 76 - 25i) with i = -1 for the left leg (lighter) and +1 for the right one.
inline constexpr Rgb kLeftLegFill{178, 101, 152};
inline constexpr Rgb kLeftLegOutline{127, 76, 101};
inline constexpr Rgb kRightLegFill{128, 51, 102};
inline constexpr Rgb kRightLegOutline{77, 26, 51};
inline constexpr Rgb kLidar{255, 0, 0};
inline constexpr Rgb kFlag{230, 51, 0};
inline constexpr Rgb kBlack{0, 0, 0};  // flag pole and outline, overlay text

inline constexpr std::array<Rgb, 15> kScene = {kSky,
                                               kCloud,
                                               kTerrainFill,
                                               kTerrainEdgeEven,
                                               kTerrainEdgeOdd,
                                               kObstacleFill,
                                               kObstacleOutline,
                                               kHullFill,
                                               kHullOutline,
                                               kLeftLegFill,
                                               kLeftLegOutline,
                                               kRightLegFill,
                                               kRightLegOutline,
                                               kLidar,
                                               kFlag};

}  // namespace strider::render::colors

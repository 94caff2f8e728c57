#pragma once
// A meshing animation of a gear pair over its whole cycle as one self-contained SVG (SMIL: plays in
// any browser, inline in the HTML report). Each frame is the pair posed at a rolled arc by the
// transmission function and put through the collision test; the pitch point turns red in the frames
// where the outlines penetrate beyond the tolerance, and the frame's result is printed under it.
#include <string>

#include "tdk/gears/mesh.hpp"

namespace tdk::gears {

struct AnimationSpec {
  int frames = 72;        ///< over the whole cycle
  double seconds = 12.0;  ///< duration of one cycle
  std::string title;
  std::string driver_label = "driver", driven_label = "driven";
};

std::string mesh_animation_svg(const MeshedPair& m, const AnimationSpec& a, double tolerance);

}  // namespace tdk::gears

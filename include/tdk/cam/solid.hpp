#pragma once
// The cylindrical cam as a solid for CAD (STEP/STL): the barrel with its grooves cut from the
// groove law (seed 001, eq. (1)) as a closed triangle mesh. Each groove is what a radial end mill of
// the groove's width leaves when its axis follows the centreline: at every cam angle its two walls
// are the developed walls of groove_curves() (offset ±w/2 normal to the developed centreline at the
// mean radius) and run radially from the groove bottom to the outer surface.
#include "tdk/cam/cylindrical_cam.hpp"
#include "tdk/io/step.hpp"
#include "tdk/io/study.hpp"

namespace tdk::cam {

struct BarrelSpec {
  double bore_diameter = 0.008;  ///< the shaft bore, m (> 0, < the groove bottom's diameter)
  double land = 0.004;           ///< axial land at both ends and between two grooves, m
  int stations = 360;            ///< cam angles round the barrel (the mesh's facets)
  int samples = 2881;            ///< points of the groove law the walls are interpolated from
};

struct Barrel {
  io::Mesh mesh;        ///< the facets (STL): quads between neighbouring stations
  io::Loft loft;        ///< the same stations as rings, one per profile point (STEP: one ruled band each)
  double length = 0.0;  ///< axial length, m: grooves × (lift + width) + (grooves + 1) × land
};

/// Reads [solid] (bore_diameter_mm, land_mm, stations); problems recorded in the study.
BarrelSpec parse_barrel(io::Section s);

/// The barrel with `g.grooves` grooves side by side along the axis; with two or more, neighbouring
/// grooves have opposite hands (one follows s(φ), the next h − s(φ)), so their followers move apart
/// as s grows. Throws InputError (key "bore_diameter_mm") when the bore does not fit inside the
/// groove bottom, RuntimeError when a developed wall folds back (the centreline bends tighter than
/// half the groove width).
Barrel barrel_solid(const CamGeometry& g, const BarrelSpec& b = {});

}  // namespace tdk::cam

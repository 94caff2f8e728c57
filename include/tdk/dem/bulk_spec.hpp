#pragma once
// The `[dem.measure]` table of a study: which bulk measures (bulk.hpp) `tdk dem run` takes of the
// final state. Keys (lengths in mm, SI inside):
//   region_min_mm, region_max_mm  box for the solid fraction and the coordination number
//   contact_gap_mm                 gap counted as a contact (default 0: overlapping spheres only)
//   heap                           "none" (default), "radial" (conical heap) or "x" (ridge along y)
//   heap_axis_mm                   [x, y] of the heap axis (radial; default [0, 0])
//   heap_floor_mm                  height of the floor the heap stands on (default 0)
//   heap_bin_mm                    profile bin width (required with a heap; about a diameter)
//   heap_sectors                   azimuthal sectors (radial; default 8)
//   heap_fit_from, heap_fit_to     the fitted band of the flank, fractions of the heap height
//                                  (default 0.2 and 0.8: the toe and the crest are left out)
#include "tdk/dem/bulk.hpp"
#include "tdk/io/study.hpp"

namespace tdk::dem {

struct BulkMeasureSpec {
  bool region = false;        ///< solid fraction and coordination requested
  Vec3 region_lo, region_hi;  ///< m
  double contact_gap = 0.0;   ///< m
  bool heap = false;          ///< heap fit requested
  HeapSpec heap_spec;
  bool any() const { return region || heap; }
};

/// Reads `[dem.measure]` under `root` (absent: nothing measured); problems go to the study.
BulkMeasureSpec parse_bulk_measures(io::Section root);

}  // namespace tdk::dem

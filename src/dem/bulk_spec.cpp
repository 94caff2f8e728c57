// `[dem.measure]`: the bulk measures a run takes of its final state (see bulk_spec.hpp).
#include "tdk/dem/bulk_spec.hpp"

#include <fmt/format.h>

namespace tdk::dem {

BulkMeasureSpec parse_bulk_measures(io::Section root) {
  BulkMeasureSpec m;
  io::Section dem = root.section("dem");
  if (!dem.has("measure")) return m;
  io::Section s = dem.section("measure");
  // --- Solid fraction / coordination box ---
  const bool has_lo = s.has("region_min_mm"), has_hi = s.has("region_max_mm");
  if (has_lo != has_hi)
    s.problem(has_lo ? "region_max_mm" : "region_min_mm", "give both region_min_mm and region_max_mm");
  if (has_lo && has_hi) {
    const auto lo = s.quantities("region_min_mm", units::mm, std::nullopt, {}, 3, 3);
    const auto hi = s.quantities("region_max_mm", units::mm, std::nullopt, {}, 3, 3);
    if (lo.size() == 3 && hi.size() == 3) {
      m.region = true;
      m.region_lo = {lo[0], lo[1], lo[2]};
      m.region_hi = {hi[0], hi[1], hi[2]};
      if (!(hi[0] > lo[0] && hi[1] > lo[1] && hi[2] > lo[2]))
        s.problem("region_max_mm", "must exceed region_min_mm on every axis");
    }
  }
  m.contact_gap = s.quantity("contact_gap_mm", units::mm, 0.0, io::Bounds::non_negative());
  // --- Heap profile and flank fit ---
  const std::string heap = s.choice("heap", {"none", "radial", "x"}, "none");
  if (heap != "none") {
    m.heap = true;
    HeapSpec& h = m.heap_spec;
    h.profile = heap == "radial" ? HeapSpec::Profile::kRadial : HeapSpec::Profile::kX;
    if (h.profile == HeapSpec::Profile::kRadial) {
      const auto a = s.quantities("heap_axis_mm", units::mm, std::vector<double>{0, 0}, {}, 2, 2);
      if (a.size() == 2) h.axis = {a[0], a[1], 0.0};
      h.sectors = static_cast<int>(s.integer("heap_sectors", 8, 1, 360));
    }
    h.floor_z = s.quantity("heap_floor_mm", units::mm, 0.0);
    h.bin_width = s.quantity("heap_bin_mm", units::mm, std::nullopt, io::Bounds::positive());
    h.fit_from = s.number("heap_fit_from", 0.2, io::Bounds{0.0, 1.0, false, true});
    h.fit_to = s.number("heap_fit_to", 0.8, io::Bounds{0.0, 1.0, true, false});
    if (!(h.fit_to > h.fit_from)) s.problem("heap_fit_to", fmt::format("must exceed heap_fit_from ({:g})", h.fit_from));
  }
  if (!m.any())
    s.problem("heap", "[dem.measure] asks for nothing", "give region_min_mm/region_max_mm or heap = \"radial\"|\"x\"");
  return m;
}

}  // namespace tdk::dem

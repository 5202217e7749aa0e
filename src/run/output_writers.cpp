#include "run/output_writers.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

#include "core/json_text.hpp"
#include "io/atomic_file.hpp"
#include "io/grain_dump.hpp"
#include "io/npy.hpp"
#include "io/run_files.hpp"
#include "render/frame_series.hpp"

namespace af::run {
namespace {

namespace fs = std::filesystem;

class FrameWriter final : public OutputWriter {
 public:
  FrameWriter(const SceneSetup& setup, int threads) : setup_(setup) {
    def_.long_side_px = setup.def.render.long_side_px;
    def_.density_from_grid = setup.density_source == DensitySource::grid;
    def_.threads = threads;
  }
  std::string files_of() const override { return "frames"; }
  void prepare(const fs::path& dir) override {
    ensure_directory(dir / run_file::kFrames);
    frames_ = std::make_unique<render::FrameSeries>(def_, dir / run_file::kFrames);
  }
  void write(const OutputContext& c) override {
    const SceneDef& s = setup_.def;
    const Simulation& sim = c.sim;
    Field2D pn;
    if (sim.gas()) pn = sim.pressure_norm();
    const auto& g = sim.grains().store();
    render::FrameInput in;
    in.width_m = s.cell.width;
    in.length_m = s.cell.length;
    in.time_s = sim.time();
    in.rho_s0 = s.grains.rho_s0;
    in.injection_pressure = s.gas.injection_pressure;
    in.grains = {g.x, g.y, g.radius};
    in.solid_fraction = &sim.medium().rho_s;
    in.pressure_norm = sim.gas() ? &pn : nullptr;
    const Domain& d = setup_.domain;
    if (d.shape == DomainShape::radial) {
      in.disk = render::PlotDisk{d.cx, d.cy, d.hole_radius, d.outer_radius};
      // The cells outside the disk keep P0 in the solver; drawn, the hole's are at P_I and the
      // rest at P0, so that the colours blend into the hole as the gas does.
      if (sim.gas()) {
        const std::vector<std::uint8_t>& inside = sim.gas()->faces().inside;
        for (int j = 0; j < pn.ny; ++j)
          for (int i = 0; i < pn.nx; ++i) {
            if (inside[pn.index(i, j)]) continue;
            const double r = std::hypot((i + 0.5) * pn.dx - d.cx, (j + 0.5) * pn.dy - d.cy);
            pn(i, j) = r < 0.5 * (d.hole_radius + d.outer_radius) ? 1.0 : 0.0;
          }
      }
    }
    frames_->write(c.index, in);
  }

 private:
  const SceneSetup& setup_;
  render::RenderDef def_;
  std::unique_ptr<render::FrameSeries> frames_;
};

class GrainDumpWriter final : public OutputWriter {
 public:
  std::string files_of() const override { return "grains"; }
  void prepare(const fs::path& dir) override { ensure_directory(dir / run_file::kGrains); }
  void write(const OutputContext& c) override {
    write_grain_dump(c.dir / run_file::grain_dump(c.index), grain_frame(c.sim, c.before));
  }
};

class FieldWriter final : public OutputWriter {
 public:
  std::string files_of() const override { return "fields"; }
  void prepare(const fs::path& dir) override { ensure_directory(dir / run_file::kFields); }
  void write(const OutputContext& c) override {
    const Simulation& sim = c.sim;
    const SimulationInfo& info = sim.info();
    const int k = c.index;
    if (sim.gas())
      write_file_atomic(c.dir / run_file::field("pressure", k),
                        npy_bytes(sim.gas()->pressure().data.data(), info.ny, info.nx));
    write_file_atomic(c.dir / run_file::field("solid_fraction", k),
                      npy_bytes(sim.medium().rho_s.data.data(), info.ny, info.nx));
    // A .npy holds numbers only: the sidecar says when and where they are (cell (0, 0)'s corner
    // at the origin, the inlet's left end; row j at y = (j + 1/2) dy).
    nlohmann::ordered_json side;
    side["t"] = sim.time(), side["step"] = sim.steps();
    side["origin"] = {0.0, 0.0}, side["spacing"] = {info.dx, info.dy};
    side["shape"] = {info.ny, info.nx};
    side["layout"] = "row-major, row 0 at the inlet (y = 0)";
    side["files"] = nlohmann::ordered_json::array();
    // The sidecar names its arrays relative to fields/.
    auto in_fields = [](const std::string& rel) { return fs::path(rel).filename().string(); };
    if (sim.gas()) side["files"].push_back(in_fields(run_file::field("pressure", k)));
    side["files"].push_back(in_fields(run_file::field("solid_fraction", k)));
    write_file_atomic(c.dir / run_file::field_side(k), json_line(side) + "\n");
  }
};

}  // namespace

std::unique_ptr<OutputWriter> make_frame_writer(const SceneSetup& setup, int threads) {
  return std::make_unique<FrameWriter>(setup, threads);
}

std::unique_ptr<OutputWriter> make_grain_dump_writer() {
  return std::make_unique<GrainDumpWriter>();
}

std::unique_ptr<OutputWriter> make_field_writer() {
  return std::make_unique<FieldWriter>();
}

}  // namespace af::run

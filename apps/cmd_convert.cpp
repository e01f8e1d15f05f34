// liftoff convert RUN.DAT [RAIL.DAT] -o case.toml: a CML Air input set (or any case liftoff
// reads) written as a native TOML case, checked to read back to the identical case.
#include <fstream>
#include <iostream>
#include <memory>

#include "apps/commands.hpp"
#include "solver/case_io.hpp"
#include "solver/error.hpp"

namespace liftoff::app {

namespace {

struct ConvertOptions {
  std::string input, rail, output;
};

void print_summary(std::ostream& os, const Case& c, const std::string& where) {
  const Slider& s = c.slider;
  os << "liftoff convert: wrote " << where << "\n"
     << "  slider " << s.length_m * 1e3 << " x " << s.width_m * 1e3 << " x " << s.thickness_m * 1e3
     << " mm, " << s.rails.size() << " rails, " << s.walls.size() << " wall profiles, "
     << s.poi.size() << " points of interest\n"
     << "  " << c.disk.radius_m.size() << " radius/skew pair(s) x " << c.disk.rpm.size()
     << " rpm, preload " << c.suspension.preload_N / 9.80665e-3 << " gf\n"
     << "  grid " << c.numerics.grid.nx << " x " << c.numerics.grid.ny;
  if (c.cml.present &&
      (c.cml.nx_rounded != c.numerics.grid.nx || c.cml.ny_rounded != c.numerics.grid.ny))
    os << " (CML Air would round it to " << c.cml.nx_rounded << " x " << c.cml.ny_rounded << ")";
  os << "\n";
  // What the case asks for that liftoff does not do (docs/cml-compatibility.md).
  if (c.contact.intermolecular)
    os << "  note: intermolecular forces are on; liftoff will refuse to run this case\n";
  if (c.cml.present) {
    const CmlRunControl& m = c.cml;
    if (m.ioldg == 1)
      os << "  note: ioldg = 1 (read x.dat/y.dat) is ignored; liftoff generates the grid\n";
    if (m.isolv == 3) os << "  note: isolv = 3 (gap extrapolation) is not supported\n";
    if (m.crown_inc_m != 0 || m.camber_inc_m != 0 || m.twist_inc_m != 0 ||
        m.taper_length_inc_m != 0 || m.taper_angle_inc_rad != 0 || m.load_inc_N != 0 ||
        m.pitch_torque_inc_Nm != 0 || m.roll_torque_inc_Nm != 0 || m.recess_inc_m != 0)
      os << "  note: sensitivity increments are kept in [cml] but liftoff runs no sensitivity "
            "cases\n";
  }
}

}  // namespace

Command add_convert(CLI::App& app) {
  auto opt = std::make_shared<ConvertOptions>();
  CLI::App* sub = app.add_subcommand(
      "convert", "Write a CML Air run.dat + rail.dat (or any case liftoff reads) as a TOML case");
  sub->add_option("input", opt->input, "CML run.dat (or a .toml case)")->required();
  sub->add_option("rail", opt->rail, "CML rail.dat (default: rail.dat beside the run.dat)");
  sub->add_option("-o,--output", opt->output, "TOML file to write ('-': standard output)")
      ->required();
  return Command{sub, [opt]() -> int {
                   Case c =
                       opt->rail.empty() ? load_case(opt->input) : read_cml(opt->input, opt->rail);
                   const std::string text = write_case_toml(c);
                   // Self-check: the TOML must read back to the same case.
                   Case back = parse_case_toml(text, opt->output);
                   back.source_file = c.source_file;  // only the "written from" comment differs
                   if (write_case_toml(back) != text) {
                     std::cerr << "liftoff convert: internal error: the TOML does not read back "
                                  "to the same case\n";
                     return 1;
                   }
                   if (opt->output == "-") {
                     std::cout << text;
                     print_summary(std::cerr, c, "standard output");
                     return 0;
                   }
                   std::ofstream out(opt->output, std::ios::binary);
                   if (!out) throw InputError(opt->output, 0, "", "cannot open for writing");
                   out << text;
                   out.close();
                   if (!out) throw InputError(opt->output, 0, "", "cannot write the file");
                   print_summary(std::cout, c, opt->output);
                   return 0;
                 }};
}

}  // namespace liftoff::app

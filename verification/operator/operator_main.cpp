// lbde_operator: the solver's discrete LB operator, built from its own step (lb::Fluid) and
// analysed with Eigen. One JSON object on stdout; lattice units.
//
//   lbde_operator periodic   [--model bgk|trt] [--lambda L] [--magic M] [--n N] [--ux U] [--uy V] [--h H]
//   lbde_operator dispersion [--model ...] [--theta RAD] [--ns 8,16,...]
//   lbde_operator shearwave  [--model ...] [--n N] [--m M] [--steps S] [--amplitudes a,b]
//   lbde_operator growth     [--model ...] [--ux U] [--uy V] [--grid G]
//   lbde_operator boundary   [--model ...] [--lambdas ...] [--magics ...] [--thetas deg,...] [--du D]
//   lbde_operator march      [--model ...] [--n N] [--ux U] [--uy V] [--steps S] [--seed A]
//   lbde_operator steady     [--model ...] --case poiseuille|zouhe [--ny N] [--g G]
#include <iostream>
#include <map>
#include <string>

#include "commands.hpp"

using namespace lbde::verification;

int main(int argc, char** argv) {
  const std::map<std::string, nlohmann::json (*)(const Args&)> cmds{
      {"periodic", cmd_periodic}, {"dispersion", cmd_dispersion}, {"shearwave", cmd_shearwave},
      {"growth", cmd_growth},     {"boundary", cmd_boundary},     {"steady", cmd_steady},        {"march", cmd_march}};
  if (argc < 2 || !cmds.count(argv[1])) {
    std::cerr << "lbde_operator: first argument must be one of periodic, dispersion, shearwave, growth, "
                 "boundary, steady, march\n";
    return 2;
  }
  try {
    const Args a = Args::parse(argc, argv, 2);
    std::cout << cmds.at(argv[1])(a).dump(1) << "\n";
  } catch (const std::exception& e) {
    std::cerr << "lbde_operator " << argv[1] << ": " << e.what() << "\n";
    return 2;
  }
  return 0;
}

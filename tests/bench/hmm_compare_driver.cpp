// The C++ side of tests/bench/compare_numpy_hmm.py: reads sequences from a text file, runs the
// k-bins start and a fixed number of Baum-Welch iterations, and prints the fitted parameters and
// the best wall time of several runs as one JSON object.
//
//   hmm_compare_driver DATA K ITERATIONS left-right|ergodic REPEATS
//
// DATA: "M D", then per sequence a line "T" and T lines of D numbers.
#include "core/error.h"
#include "core/hmm.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <string>

namespace {

std::vector<Eigen::MatrixXd> ReadSequences(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw hst::core::InputError(path + ": cannot open");
  int M = 0, D = 0;
  if (!(in >> M >> D) || M < 1 || D < 1) throw hst::core::InputError(path + ": expected \"M D\" first");
  std::vector<Eigen::MatrixXd> out;
  for (int m = 0; m < M; ++m) {
    int T = 0;
    if (!(in >> T) || T < 1) throw hst::core::InputError(path + ": bad length of sequence " + std::to_string(m));
    Eigen::MatrixXd s(T, D);
    for (int t = 0; t < T; ++t)
      for (int d = 0; d < D; ++d)
        if (!(in >> s(t, d))) throw hst::core::InputError(path + ": sequence " + std::to_string(m) + " is short");
    out.push_back(std::move(s));
  }
  return out;
}

nlohmann::json Matrix(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 6) {
    std::cerr << "usage: hmm_compare_driver DATA K ITERATIONS left-right|ergodic REPEATS\n";
    return 2;
  }
  try {
    const std::vector<Eigen::MatrixXd> data = ReadSequences(argv[1]);
    hst::core::HmmOptions o;
    o.states = std::stoi(argv[2]);
    o.max_iter = std::stoi(argv[3]);
    o.tol = 0.0;
    o.topology = std::string(argv[4]) == "ergodic" ? hst::core::HmmTopology::kErgodic
                                                    : hst::core::HmmTopology::kLeftRight;
    const int repeats = std::max(1, std::stoi(argv[5]));
    hst::core::HmmFit fit;
    double best = 1e300;
    for (int r = 0; r < repeats; ++r) {
      const auto start = std::chrono::steady_clock::now();
      fit = hst::core::FitHmm(data, o);
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    nlohmann::json out;
    out["seconds"] = best;
    out["iterations"] = fit.iterations;
    out["loglik"] = fit.loglik;
    out["history"] = fit.history;
    out["initial"] = std::vector<double>(fit.model.initial.data(), fit.model.initial.data() + fit.model.K());
    out["transition"] = Matrix(fit.model.transition);
    out["means"] = Matrix(fit.model.states.means);
    nlohmann::json covs = nlohmann::json::array();
    for (const Eigen::MatrixXd& S : fit.model.states.covariances) covs.push_back(Matrix(S));
    out["covariances"] = covs;
    std::cout << out.dump() << "\n";
    return 0;
  } catch (const hst::core::InputError& e) {
    std::cerr << "hmm_compare_driver: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "hmm_compare_driver: " << e.what() << "\n";
    return 1;
  }
}

// em_compare: the project's side of tests/bench/compare_sklearn.py.
//
//   em_compare DATA.csv INIT.json [--max-iter N] [--tol T] [--reg R] [--repeats R]
//
// DATA.csv: a header row, then one point per row, comma-separated numbers. INIT.json: the start
// as {"weights": [K], "means": [[D] x K], "covariances": [[[D] x D] x K]}. Runs EM from that
// start `repeats` times and prints one JSON object: the fitted parameters, loglik, the
// per-iteration history, iterations, the best and median wall time of one fit and the best
// CPU time.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "core/em.h"
#include "core/error.h"

namespace {

using hst::core::InputError;

Eigen::MatrixXd ReadCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, 0, "cannot open");
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::vector<double>> rows;
  long number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    std::vector<double> row;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str()) throw InputError(path, number, static_cast<long>(row.size()) + 1, "not a number");
      row.push_back(v);
    }
    if (!rows.empty() && row.size() != rows[0].size()) throw InputError(path, number, 0, "ragged row");
    rows.push_back(std::move(row));
  }
  if (rows.empty()) throw InputError(path, 0, 0, "no data rows");
  Eigen::MatrixXd data(rows.size(), rows[0].size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < rows[i].size(); ++j) data(i, j) = rows[i][j];
  return data;
}

hst::core::GaussianMixture ReadInit(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, 0, "cannot open");
  const nlohmann::json j = nlohmann::json::parse(in);
  hst::core::GaussianMixture m;
  const auto weights = j.at("weights").get<std::vector<double>>();
  const auto means = j.at("means").get<std::vector<std::vector<double>>>();
  const auto covs = j.at("covariances").get<std::vector<std::vector<std::vector<double>>>>();
  const int k = static_cast<int>(weights.size());
  const int d = means.empty() ? 0 : static_cast<int>(means[0].size());
  m.weights = Eigen::Map<const Eigen::VectorXd>(weights.data(), k);
  m.means.resize(k, d);
  m.covariances.assign(k, Eigen::MatrixXd(d, d));
  for (int c = 0; c < k; ++c)
    for (int a = 0; a < d; ++a) {
      m.means(c, a) = means.at(c).at(a);
      for (int b = 0; b < d; ++b) m.covariances[c](a, b) = covs.at(c).at(a).at(b);
    }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: em_compare DATA.csv INIT.json [--max-iter N] [--tol T] [--reg R] [--repeats R]\n");
    return 2;
  }
  try {
    hst::core::EmOptions options;
    options.init = hst::core::EmInit::kGiven;
    int repeats = 1;
    for (int a = 3; a + 1 < argc; a += 2) {
      const std::string flag = argv[a];
      const std::string value = argv[a + 1];
      if (flag == "--max-iter") options.max_iter = std::stoi(value);
      else if (flag == "--tol") options.tol = std::stod(value);
      else if (flag == "--reg") options.reg = std::stod(value);
      else if (flag == "--repeats") repeats = std::max(1, std::stoi(value));
      else throw InputError("unknown option " + flag);
    }
    const Eigen::MatrixXd data = ReadCsv(argv[1]);
    options.initial = ReadInit(argv[2]);
    options.components = options.initial.K();

    // wall time as the fit reports it, and this process's CPU time (what other load on the
    // machine does not inflate)
    std::vector<double> seconds, cpu_seconds;
    hst::core::EmResult fit;
    for (int r = 0; r < repeats; ++r) {
      const std::clock_t c0 = std::clock();
      fit = hst::core::FitGaussianMixture(data, options);
      cpu_seconds.push_back(static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
      seconds.push_back(fit.seconds);
    }
    std::sort(seconds.begin(), seconds.end());
    std::sort(cpu_seconds.begin(), cpu_seconds.end());

    nlohmann::json out;
    const auto& m = fit.model;
    out["weights"] = std::vector<double>(m.weights.data(), m.weights.data() + m.K());
    for (int c = 0; c < m.K(); ++c) {
      std::vector<double> mean(m.D());
      std::vector<std::vector<double>> cov(m.D(), std::vector<double>(m.D()));
      for (int a = 0; a < m.D(); ++a) {
        mean[a] = m.means(c, a);
        for (int b = 0; b < m.D(); ++b) cov[a][b] = m.covariances[c](a, b);
      }
      out["means"].push_back(mean);
      out["covariances"].push_back(cov);
    }
    out["loglik"] = fit.loglik;
    out["loglik_mean"] = fit.loglik_mean;
    out["history"] = fit.history;
    out["iterations"] = fit.iterations;
    out["converged"] = fit.converged;
    out["reseeds"] = fit.reseeds;
    out["seconds_best"] = seconds.front();
    out["seconds_median"] = seconds[seconds.size() / 2];
    out["cpu_seconds_best"] = cpu_seconds.front();
    out["instruction_set"] = fit.instruction_set;
    std::cout << out.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "em_compare: %s\n", e.what());
    return 3;
  }
}

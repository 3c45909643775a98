#include "costs/cost.h"

#include <cmath>
#include <stdexcept>
#include <string_view>

namespace hbmpc::costs {
namespace {

std::string JoinNames(const std::vector<std::string>& names) {
  std::string joined;
  for (const std::string& name : names) {
    if (!joined.empty()) joined += ", ";
    joined += name;
  }
  return joined;
}

void CheckWeight(const std::string& what, double weight) {
  if (!std::isfinite(weight) || weight < 0.0) {
    throw std::invalid_argument(what + " must be finite and >= 0 (got " + std::to_string(weight) +
                                ")");
  }
}

}  // namespace

double Cost::StageCost(const double* residual) const {
  double total = 0.0;
  const double* term_residual = residual;
  for (const CostTerm& term : terms_) {
    // Skipping zero weights keeps a saturated (DBL_MAX) or NaN entry of an unused term from
    // reaching the total; the MPC-hb configuration zeroes every term but one.
    if (term.weight != 0.0) {
      total += term.weight *
               NormValue(term.norm, Eigen::Map<const Eigen::VectorXd>(term_residual, term.dim));
    }
    term_residual += term.dim;
  }
  return total;
}

std::vector<std::string> Cost::ParameterNames() const {
  std::vector<std::string> names;
  for (const CostTerm& term : terms_) {
    names.push_back("weight." + term.name);
    const int count = NormParameterCount(term.norm.type);
    if (count >= 1) names.push_back(term.name + ".p");
    if (count >= 2) names.push_back(term.name + ".q");
  }
  return names;
}

void Cost::SetParameter(const std::string& name, double value) {
  const auto unknown = [&] {
    return std::invalid_argument("unknown cost parameter '" + name +
                                 "'; allowed: " + JoinNames(ParameterNames()));
  };
  constexpr std::string_view kWeightPrefix = "weight.";
  if (name.starts_with(kWeightPrefix)) {
    const std::string_view term_name = std::string_view(name).substr(kWeightPrefix.size());
    for (CostTerm& term : terms_) {
      if (term.name == term_name) {
        CheckWeight("cost parameter '" + name + "'", value);
        term.weight = value;
        return;
      }
    }
    throw unknown();
  }
  const std::size_t dot = name.rfind('.');
  if (dot == std::string::npos) throw unknown();
  const std::string_view term_name = std::string_view(name).substr(0, dot);
  const std::string_view parameter = std::string_view(name).substr(dot + 1);
  for (CostTerm& term : terms_) {
    if (term.name != term_name) continue;
    const int count = NormParameterCount(term.norm.type);
    Norm changed = term.norm;
    if (parameter == "p" && count >= 1) {
      changed.p = value;
    } else if (parameter == "q" && count >= 2) {
      changed.q = value;
    } else {
      throw unknown();
    }
    try {
      ValidateNorm(changed);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("cost parameter '" + name + "': " + e.what());
    }
    term.norm = changed;
    return;
  }
  throw unknown();
}

void Cost::SetTarget(const double /*target*/[3]) {
  throw std::invalid_argument("this task has no target");
}

void Cost::SetTerms(std::vector<CostTerm> terms) {
  int dim = 0;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const CostTerm& term = terms[i];
    if (term.name.empty()) {
      throw std::invalid_argument("cost term " + std::to_string(i) + " has no name");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (terms[j].name == term.name) {
        throw std::invalid_argument("cost term '" + term.name + "' is declared twice");
      }
    }
    if (term.dim <= 0) {
      throw std::invalid_argument("cost term '" + term.name + "': dim must be > 0 (got " +
                                  std::to_string(term.dim) + ")");
    }
    try {
      ValidateNorm(term.norm);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("cost term '" + term.name + "': " + e.what());
    }
    CheckWeight("cost term '" + term.name + "' weight", term.weight);
    dim += term.dim;
  }
  terms_ = std::move(terms);
  residual_dim_ = dim;
}

}  // namespace hbmpc::costs

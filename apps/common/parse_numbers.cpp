#include "parse_numbers.hpp"

#include "creepkit/core/excerpt.hpp"

#include <cmath>
#include <stdexcept>

namespace creepkit::app {

std::optional<double> parse_finite_number(const std::string& token) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(token, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used == 0 || used != token.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::vector<double> parse_number_list(const std::string& text, const std::string& option, std::size_t expected) {
  std::vector<double> out;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = text.find(',', pos);
    const std::string tok = text.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    const std::optional<double> v = parse_finite_number(tok);
    if (!v) throw std::invalid_argument(option + ": '" + core::excerpt(tok) + "' is not a finite number (expected a comma-separated list)");
    out.push_back(*v);
    if (end == std::string::npos) break;
    pos = end + 1;
  }
  if (expected && out.size() != expected)
    throw std::invalid_argument(option + ": expected " + std::to_string(expected) + " comma-separated numbers, got " +
                                std::to_string(out.size()));
  return out;
}

}  // namespace creepkit::app

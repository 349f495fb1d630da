#include "gwflow/coarsegrain/kernel_view.hpp"

#include <fmt/core.h>

#include <cmath>
#include <functional>
#include <utility>
#include <stdexcept>
#include <vector>


namespace gwflow::cg {

KernelSpec parse_kernel_spec(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos)
    throw std::invalid_argument(fmt::format("kernel '{}': expected shape:width, e.g. gauss:0.002", text));
  KernelSpec k;
  k.shape = kernel_shape(text.substr(0, colon));
  if (k.shape == KernelShape::exact)
    throw std::invalid_argument("kernel 'exact' has no width (it is each grain's own volume): use gauss, lucy or heaviside");
  try {
    k.width = std::stod(text.substr(colon + 1));
  } catch (const std::exception&) {
    throw std::invalid_argument(fmt::format("kernel '{}': the width must be a number [m]", text));
  }
  if (!(k.width > 0) || !std::isfinite(k.width))
    throw std::invalid_argument(fmt::format("kernel '{}': the width must be > 0 [m]", text));
  return k;
}

KernelView::KernelView(std::vector<double> z, const KernelSpec& kernel) : z_(std::move(z)) {
  std::function<double(double)> cdf;
  switch (kernel.shape) {
    case KernelShape::gauss: cdf = [k = GaussKernel{kernel.width}](double s) { return k.cdf(s); }; break;
    case KernelShape::lucy: cdf = [k = LucyKernel{kernel.width}](double s) { return k.cdf(s); }; break;
    case KernelShape::heaviside: cdf = [k = HeavisideKernel{kernel.width}](double s) { return k.cdf(s); }; break;
    case KernelShape::exact: throw std::invalid_argument("kernel view: the exact kernel has no width");
  }
  const size_t n = z_.size();
  if (n == 0) throw std::invalid_argument("kernel view: no depths");
  // Faces from the centres, the bed at z = 0 (each centre is the midpoint of its cell).
  std::vector<double> face(n + 1, 0.0);
  for (size_t i = 0; i < n; ++i) face[i + 1] = 2.0 * z_[i] - face[i];
  weights_.assign(n, std::vector<double>(n));
  for (size_t j = 0; j < n; ++j)
    for (size_t i = 0; i < n; ++i) weights_[j][i] = cdf(z_[j] - face[i]) - cdf(z_[j] - face[i + 1]);
  label_ = fmt::format("{}:{}", kernel_name(kernel.shape), kernel.width);
}

Profiles KernelView::apply(const Profiles& model) const {
  const size_t n = z_.size();
  if (model.z != z_) throw std::invalid_argument("kernel view: the profiles are on other depths than the view's");
  if (!model.has("alpha_s")) throw std::invalid_argument("kernel view: the profiles have no alpha_s");
  auto convolve = [&](const std::vector<double>& f) {
    std::vector<double> out(n, 0.0);
    for (size_t j = 0; j < n; ++j)
      for (size_t i = 0; i < n; ++i) out[j] += weights_[j][i] * f[i];
    return out;
  };
  const std::vector<double>& alpha = model.get("alpha_s");
  const std::vector<double> alpha_seen = convolve(alpha);
  Profiles out;
  out.z = z_;
  out.attributes = model.attributes;
  out.attributes.emplace_back("kernel_view", label_);
  for (const auto& [name, values] : model.columns) {
    if (name == "alpha_s") {
      out.add(name, alpha_seen);
    } else if (name == "p_s") {
      out.add(name, convolve(values));
    } else if (name == "u_s" || name == "theta") {
      std::vector<double> weighted(n);
      for (size_t i = 0; i < n; ++i) weighted[i] = alpha[i] * values[i];
      std::vector<double> seen = convolve(weighted);
      for (size_t j = 0; j < n; ++j) seen[j] = alpha_seen[j] > 0 ? seen[j] / alpha_seen[j] : values[j];
      out.add(name, seen);
    } else {
      out.add(name, values);
    }
  }
  return out;
}

Profiles as_coarse_grained(const Profiles& model, const KernelSpec& kernel) {
  return KernelView(model.z, kernel).apply(model);
}

}  // namespace gwflow::cg

// Gradient ascent with a constant learning rate: theta <- theta + alpha g (eq. 2).
#include "updaters/gd.hpp"

namespace pgbench {
namespace {

class GdUpdater final : public Updater {
 public:
  explicit GdUpdater(double lr) : lr_(lr) {}
  void reset(const Vec&) override {}
  void update(Vec& params, const Vec& gradient, double) override { params += lr_ * gradient; }

 private:
  double lr_;
};

}  // namespace

std::unique_ptr<Updater> make_gd_updater(const CoreConfig& core, const ParamLayout&) {
  return std::make_unique<GdUpdater>(core.updater.lr.value_or(0.0));
}

}  // namespace pgbench

// Prescribed manoeuvres (physics.md §7.1).
#include <cmath>

#include "ihi/error.hpp"
#include "ihi/motion.hpp"

namespace ihi {
namespace {

// Constant body velocity (u, 0, 0) along the initial heading: x = x0 + u t cos(psi0), ...
class straight_line final : public motion {
public:
    straight_line(double u, pose start, const char* name) : u_(u), start_(start), name_(name) {}
    motion_sample sample(double t) const override {
        motion_sample s;
        s.pose = {start_.x + u_ * t * std::cos(start_.psi), start_.y + u_ * t * std::sin(start_.psi), start_.psi};
        s.velocity = {u_, 0.0, 0.0};
        return s;
    }
    std::string type() const override { return name_; }
    double nominal_speed() const override { return std::abs(u_); }

private:
    double u_;
    pose start_;
    const char* name_;
};

void check_speed(double speed) {
    if (!std::isfinite(speed) || speed <= 0.0 || speed > 20.0)
        throw error(errc::invalid_input, "manoeuvre.speed: must be in (0, 20] m/s");
}

}  // namespace

std::shared_ptr<const motion> make_straight(double speed, pose start) {
    check_speed(speed);
    return std::make_shared<straight_line>(speed, start, "straight");
}

std::shared_ptr<const motion> make_backing(double speed, pose start) {
    check_speed(speed);
    return std::make_shared<straight_line>(-speed, start, "backing");
}

}  // namespace ihi

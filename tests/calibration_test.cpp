// The bounded least squares of `ihi calibrate` (libihi/src/calibration.cpp) on problems with
// answers known by hand: linear models (exact solution, the covariance of linear regression),
// a nonlinear one, a bound, and the refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "ihi/calibration.hpp"
#include "ihi/error.hpp"
#include "ihi/random.hpp"

namespace {

// Residuals r_i = (x_0 a_i + x_1 b_i - m_i) / u: a linear model like total X = κ_b B + κ_c C.
struct linear_problem {
    std::vector<double> a, b, m;
    double u = 1.0;
    int calls = 0;
    ihi::lsq_batch_fn fn() {
        return [this](const std::vector<std::vector<double>>& pts) {
            ++calls;
            std::vector<std::vector<double>> out;
            for (const auto& x : pts) {
                std::vector<double> r;
                for (std::size_t i = 0; i < a.size(); ++i)
                    r.push_back((x[0] * a[i] + (x.size() > 1 ? x[1] * b[i] : 0.0) - m[i]) / u);
                out.push_back(r);
            }
            return out;
        };
    }
};

// A standard normal from a counter (splitmix64 + Box-Muller): the same numbers on every platform.
double normal(std::uint64_t i) {
    const double u1 = ihi::random::open_unit(ihi::random::splitmix64(2 * i));
    const double u2 = ihi::random::open_unit(ihi::random::splitmix64(2 * i + 1));
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

}  // namespace

TEST(LeastSquares, NoiseFreeLinearModelIsRecoveredInOneGaussNewtonStep) {
    // Breaking-like a_i (slowly rising with speed) and clearing-like b_i (~ v^2): independent columns.
    linear_problem p;
    for (int i = 1; i <= 6; ++i) {
        const double v = 0.05 * i;
        p.a.push_back(-60.0 - 40.0 * v);
        p.b.push_back(-300.0 * v * v);
        p.m.push_back(1.3 * p.a.back() + 0.8 * p.b.back());
    }
    const ihi::lsq_result f =
        ihi::fit_bounded_least_squares({{"kb", 1.0, 0.1, 10.0}, {"kc", 1.0, 0.1, 10.0}}, 6, p.fn());
    EXPECT_TRUE(f.converged) << f.stop_reason;
    EXPECT_NEAR(f.x[0], 1.3, 1e-10);
    EXPECT_NEAR(f.x[1], 0.8, 1e-10);
    EXPECT_EQ(f.history.size(), 1u);  // a linear model: the first (Gauss-Newton) step lands on the solution
    EXPECT_EQ(f.history[0].lambda, 0.0);
    EXPECT_EQ(f.at_bound, (std::vector<int>{0, 0}));
    EXPECT_LT(f.cost, 1e-18);
    // The Jacobian of a linear model by central differences is exact to rounding: J = [a b] / u.
    for (int i = 0; i < 6; ++i) {
        EXPECT_NEAR(f.jacobian[i][0], p.a[i], 1e-9 * std::abs(p.a[i]));
        EXPECT_NEAR(f.jacobian[i][1], p.b[i], 1e-9 * std::abs(p.b[i]));
    }
}

TEST(LeastSquares, NoisyLinearFitIsWithinThreeStandardErrorsWhichMatchTheHandFormula) {
    // One factor: m_i = k a_i + sigma z_i. Linear regression through the origin: k^ = Σ a m / Σ a²,
    // and with u = sigma the covariance (JᵀJ)⁻¹ = sigma² / Σ a² exactly (standard_error_unscaled);
    // the s²-scaled standard error estimates the same sigma from the scatter.
    linear_problem p;
    const double sigma = 2.0, k = 1.3;
    double saa = 0.0, sam = 0.0;
    for (int i = 0; i < 12; ++i) {
        p.a.push_back(-50.0 - 10.0 * i);
        p.m.push_back(k * p.a.back() + sigma * normal(100 + static_cast<std::uint64_t>(i)));
        saa += p.a.back() * p.a.back();
        sam += p.a.back() * p.m.back();
    }
    p.u = sigma;
    const ihi::lsq_result f = ihi::fit_bounded_least_squares({{"k", 1.0, 0.1, 10.0}}, p.a.size(), p.fn());
    const double hand_se = sigma / std::sqrt(saa);
    EXPECT_NEAR(f.x[0], sam / saa, 1e-10);
    EXPECT_NEAR(f.standard_error_unscaled[0], hand_se, 1e-9 * hand_se);
    EXPECT_LE(std::abs(f.x[0] - k), 3.0 * f.standard_error[0]);
    EXPECT_GT(f.standard_error[0], 0.5 * hand_se);
    EXPECT_LT(f.standard_error[0], 2.0 * hand_se);
    EXPECT_EQ(f.dof, 11);
    EXPECT_NEAR(f.s2, f.cost / 11.0, 1e-12 * f.s2);
}

TEST(LeastSquares, NonlinearExponentialFitConvergesFromAFarStart) {
    // y = A exp(B t), A = 2, B = -0.7, exact data: Levenberg-Marquardt from (1, 0).
    std::vector<double> t, y;
    for (int i = 0; i < 10; ++i) {
        t.push_back(0.3 * i);
        y.push_back(2.0 * std::exp(-0.7 * t.back()));
    }
    const ihi::lsq_batch_fn fn = [&](const std::vector<std::vector<double>>& pts) {
        std::vector<std::vector<double>> out;
        for (const auto& x : pts) {
            std::vector<double> r;
            for (std::size_t i = 0; i < t.size(); ++i) r.push_back(x[0] * std::exp(x[1] * t[i]) - y[i]);
            out.push_back(r);
        }
        return out;
    };
    ihi::lsq_settings s;
    s.max_iterations = 50;
    const ihi::lsq_result f =
        ihi::fit_bounded_least_squares({{"A", 1.0, 0.0, 10.0}, {"B", 0.0, -5.0, 5.0}}, t.size(), fn, s);
    EXPECT_TRUE(f.converged) << f.stop_reason;
    EXPECT_NEAR(f.x[0], 2.0, 1e-6);
    EXPECT_NEAR(f.x[1], -0.7, 1e-6);
}

TEST(LeastSquares, AFactorPushedPastItsBoundStopsThereAndIsReported) {
    // The data want k = 20 but the bound is 10: k = 10 exactly, flagged, no standard error; the
    // other factor is still fitted (with its own standard error).
    linear_problem p;
    for (int i = 1; i <= 5; ++i) {
        p.a.push_back(-10.0 * i);
        p.b.push_back(-3.0 * i * i);
        p.m.push_back(20.0 * p.a.back() + 0.8 * p.b.back());
    }
    const ihi::lsq_result f =
        ihi::fit_bounded_least_squares({{"kb", 1.0, 0.1, 10.0}, {"kc", 1.0, 0.1, 10.0}}, 5, p.fn());
    EXPECT_EQ(f.x[0], 10.0);
    EXPECT_EQ(f.at_bound[0], 1);
    EXPECT_EQ(f.at_bound[1], 0);
    EXPECT_TRUE(std::isnan(f.standard_error[0]));
    EXPECT_TRUE(std::isfinite(f.standard_error[1]));
    EXPECT_EQ(f.correlation[1][1], 1.0);
    // Conditional on kb = 10 the best kc solves Σ b (10 a + kc b - m) = 0.
    double sbb = 0.0, sbr = 0.0;
    for (int i = 0; i < 5; ++i) {
        sbb += p.b[i] * p.b[i];
        sbr += p.b[i] * (p.m[i] - 10.0 * p.a[i]);
    }
    EXPECT_NEAR(f.x[1], std::clamp(sbr / sbb, 0.1, 10.0), 1e-8);
}

TEST(LeastSquares, FewerResidualsThanParametersOrIndistinguishableOnesAreRefused) {
    linear_problem p;
    p.a = {-1.0};
    p.b = {-2.0};
    p.m = {-3.0};
    try {
        ihi::fit_bounded_least_squares({{"kb", 1.0, 0.1, 10.0}, {"kc", 1.0, 0.1, 10.0}}, 1, p.fn());
        FAIL() << "no error";
    } catch (const ihi::error& e) {
        EXPECT_EQ(e.code(), ihi::errc::invalid_input);
        EXPECT_NE(std::string(e.what()).find("1 residuals cannot determine 2 parameters"), std::string::npos)
            << e.what();
    }
    EXPECT_EQ(p.calls, 0);  // refused before evaluating anything
    // Proportional columns (b = 2 a): the data cannot tell the factors apart.
    p.a = {-1.0, -2.0, -3.0};
    p.b = {-2.0, -4.0, -6.0};
    p.m = {-3.0, -6.0, -9.0};
    try {
        ihi::fit_bounded_least_squares({{"kb", 1.0, 0.1, 10.0}, {"kc", 1.0, 0.1, 10.0}}, 3, p.fn());
        FAIL() << "no error";
    } catch (const ihi::error& e) {
        EXPECT_NE(std::string(e.what()).find("do not determine kb, kc separately"), std::string::npos) << e.what();
    }
    EXPECT_THROW(ihi::fit_bounded_least_squares({{"k", 1.0, 2.0, 1.0}}, 3, p.fn()), ihi::error);  // lo > hi
}

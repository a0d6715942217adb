// The visual Jacobian (section 7, eqs 102-113) against finite differences of
// projection after forward kinematics, the classical interaction matrix of an
// image point (Chaumette & Hutchinson; ViSP's vpFeaturePoint), and the
// Multivector forms of the printed equations.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include <opencv2/calib3d.hpp>

#include "cgakin/control/stereo_head.hpp"
#include "cgakin/control/visual_jacobian.hpp"
#include "cgakin/kinematics/forward.hpp"
#include "cgakin/kinematics/frames.hpp"
#include "test_support.hpp"

namespace cgakin {
namespace {

using test::uniform;

Eigen::Vector3d rand3(double s = 1.0) { return {uniform(-s, s), uniform(-s, s), uniform(-s, s)}; }

cv::Matx33d rotation(const Eigen::Vector3d& axis_angle) {
  cv::Matx33d R;
  cv::Rodrigues(cv::Vec3d(axis_angle[0], axis_angle[1], axis_angle[2]), R);
  return R;
}

/// A camera with random intrinsics (with skew) looking from `centre` at `look`.
Camera random_camera(const Eigen::Vector3d& centre, const Eigen::Vector3d& look) {
  const Eigen::Vector3d z = (look - centre).normalized();
  Eigen::Vector3d x = z.cross(rand3()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  cv::Matx33d R;
  for (int c = 0; c < 3; ++c) R(0, c) = x[c], R(1, c) = y[c], R(2, c) = z[c];
  const Eigen::Vector3d t = -matx_mul(R, centre);
  const cv::Matx33d K(uniform(400, 900), uniform(-2, 2), uniform(300, 340), 0, uniform(400, 900), uniform(220, 260), 0, 0, 1);
  return Camera(K, {}, R, t);
}

/// A random chain of n joints (the last one prismatic when `prismatic`), lines within `s` of the origin.
Chain random_chain(int n, double s, bool prismatic) {
  std::vector<Joint> joints(n);
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d p = rand3(s), d = rand3().normalized();
    joints[j].name = "j" + std::to_string(j);
    if (prismatic && j == n - 1) {
      joints[j].type = JointType::prismatic;
      joints[j].axis = kin::line_at_infinity(d);
    } else {
      joints[j].axis = kin::line_bivector(p, d);
    }
  }
  const Eigen::Vector3d t(uniform(-s, s), uniform(-s, s), uniform(-s, s));
  return Chain(joints, translator(t) * kin::rotor_axis_angle(rand3().normalized(), uniform(-3, 3)));
}

Eigen::Vector2d pixel(const cv::Matx33d& K, const Eigen::Vector3d& xc) {
  return {(K(0, 0) * xc[0] + K(0, 1) * xc[1]) / xc[2] + K(0, 2), K(1, 1) * xc[1] / xc[2] + K(1, 2)};
}
Eigen::Vector3d to_camera(const Camera& c, const Eigen::Vector3d& x) {
  return matx_mul(c.R(), x) + c.t();
}
Eigen::Vector3d tip_point(const Chain& chain, const std::vector<double>& q, const Eigen::Vector3d& x_tip) {
  double T[16];
  tip_pose(chain, q.data(), q.size(), T);
  return {T[0] * x_tip[0] + T[1] * x_tip[1] + T[2] * x_tip[2] + T[3],
          T[4] * x_tip[0] + T[5] * x_tip[1] + T[6] * x_tip[2] + T[7],
          T[8] * x_tip[0] + T[9] * x_tip[1] + T[10] * x_tip[2] + T[11]};
}

/// Central finite differences (2 x n) of q -> pixel(q); step per joint.
template <class F>
Eigen::MatrixXd central(F&& pix, std::vector<double> q, const std::vector<double>& steps) {
  Eigen::MatrixXd J(2, q.size());
  for (std::size_t j = 0; j < q.size(); ++j) {
    const double q0 = q[j], step = steps[j];
    q[j] = q0 + step;
    const Eigen::Vector2d a = pix(q);
    q[j] = q0 - step;
    const Eigen::Vector2d b = pix(q);
    q[j] = q0;
    J.col(j) = (a - b) / (2 * step);
  }
  return J;
}

Eigen::MatrixXd kernel(const Camera& cam, const Chain& chain, const std::vector<double>& q, const Eigen::Vector3d& x,
                       VisualCase c) {
  ChainData data(chain);
  std::vector<double> J(2 * chain.dof());
  visual_jacobian(cam, chain, data, q.data(), q.size(), x, c, J.data());
  return Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(J.data(), 2, chain.dof());
}

TEST(ControlVisualJacobian, CameraLinesAreWedgesOfPlanes) {
  const Camera cam = random_camera({0, 0, 0}, {0.1, 0.2, 1.0});
  const auto pi = cam.planes();
  const auto L = camera_lines(cam);
  test::expect_close(L[0], pi[0] ^ pi[2], 1e-12);  // (109)
  test::expect_close(L[1], pi[1] ^ pi[2], 1e-12);  // (110)
  EXPECT_NEAR(L[0].grade(2).norm(), L[0].norm(), 1e-12);  // a bivector: the line of two planes
}

TEST(ControlVisualJacobian, Eq108HasTheSignOf107Negated) {
  // A point moving with velocity v past a fixed camera: sdot from central differences of the
  // projection against image_velocity (the sign of (107)) and the printed (108) (opposite sign).
  for (int it = 0; it < 100; ++it) {
    const double s = it % 2 ? 1.0 : 1000.0;  // metres and millimetres
    const Eigen::Vector3d look = s * rand3(0.2);
    const Camera cam = random_camera(look + 1.5 * s * rand3().normalized(), look);
    const Eigen::Vector3d x = look + s * rand3(0.1);
    const Eigen::Vector3d v = s * rand3();
    const Multivector X = up(x[0], x[1], x[2]);
    const Multivector V = v[0] * basis::e1 + v[1] * basis::e2 + v[2] * basis::e3;
    const Multivector Xdot = V + x.dot(v) * basis::einf;  // d/dt up(x + t v)
    const double h = 1e-5;
    const Eigen::Vector2d fd =
        (pixel(cam.K(), to_camera(cam, x + h * v)) - pixel(cam.K(), to_camera(cam, x - h * v))) / (2 * h);
    const Eigen::Vector2d sd = image_velocity(cam, X, Xdot);
    EXPECT_LT((sd - fd).norm(), 1e-7 * fd.norm() + 1e-9);
    const auto L = camera_lines(cam);
    const auto pi = cam.planes();
    const double m3 = (pi[2] | X).scalar(), kappa = 1 / (m3 * m3);
    const Eigen::Vector2d printed(kappa * ((X | L[0]) | Xdot).scalar(), kappa * ((X | L[1]) | Xdot).scalar());  // (108)
    EXPECT_LT((printed + fd).norm(), 1e-7 * fd.norm() + 1e-9);
    // (107) as printed: kappa [(pi3.X) pi1 - (pi1.X) pi3] . Xdot
    const double m1 = (pi[0] | X).scalar();
    EXPECT_NEAR(kappa * ((m3 * pi[0] - m1 * pi[2]) | Xdot).scalar(), fd[0], 1e-7 * fd.norm() + 1e-9);
  }
}

TEST(ControlVisualJacobian, EyeToHandMatchesFiniteDifferences) {
  for (int it = 0; it < 100; ++it) {
    const double s = it % 2 ? 1.0 : 1000.0;
    const Chain chain = random_chain(3 + it % 3, 0.3 * s, it % 4 == 0);
    std::vector<double> q(chain.dof());
    for (auto& v : q) v = uniform(-1.5, 1.5);
    const Eigen::Vector3d x_tip = rand3(0.2 * s);
    const Eigen::Vector3d xw = tip_point(chain, q, x_tip);
    const Camera cam = random_camera(xw + Eigen::Vector3d(0.3, 0.5, -1.5) * s + rand3(0.2 * s), xw);
    const Eigen::MatrixXd J = kernel(cam, chain, q, x_tip, VisualCase::eye_to_hand);
    // steps: 1e-6 rad for revolute joints, 1e-6 lengths for prismatic ones
    std::vector<double> steps(chain.dof(), 1e-6);
    for (std::size_t j = 0; j < chain.dof(); ++j)
      if (chain.is_prismatic(j)) steps[j] = 1e-6 * s;
    const Eigen::MatrixXd fd2 = central([&](const std::vector<double>& qq) {
      return pixel(cam.K(), to_camera(cam, tip_point(chain, qq, x_tip)));
    }, q, steps);
    EXPECT_LT((J - fd2).cwiseAbs().maxCoeff(), 1e-7 * fd2.cwiseAbs().maxCoeff()) << "J\n" << J << "\nfd\n" << fd2;
  }
}

TEST(ControlVisualJacobian, EyeInHandMatchesFiniteDifferences) {
  for (int it = 0; it < 100; ++it) {
    const double s = it % 2 ? 1.0 : 1000.0;
    const Chain chain = random_chain(2 + it % 4, 0.3 * s, it % 5 == 0);
    std::vector<double> q(chain.dof());
    for (auto& v : q) v = uniform(-1.5, 1.5);
    double T[16];
    tip_pose(chain, q.data(), q.size(), T);
    const Eigen::Vector3d tip(T[3], T[7], T[11]);
    // The camera's pose relative to the tip frame; the point 1-2 lengths in front of the camera.
    const Camera rel = random_camera(rand3(0.1 * s), rand3(1.0 * s));
    Eigen::Matrix3d Rt;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) Rt(r, c) = T[4 * r + c];
    const Eigen::Vector3d crel = rel.center();
    const Eigen::Vector3d cw = Rt * Eigen::Vector3d(crel[0], crel[1], crel[2]) + tip;
    const cv::Matx33d Rr = rel.R();
    const Eigen::Vector3d zt(Rr(2, 0), Rr(2, 1), Rr(2, 2));
    const Eigen::Vector3d x = cw + (Rt * zt) * uniform(1.0, 2.0) * s + rand3(0.2 * s);
    auto pix = [&](const std::vector<double>& qq) {
      double Tq[16];
      tip_pose(chain, qq.data(), qq.size(), Tq);
      Eigen::Matrix3d R;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) R(r, c) = Tq[4 * r + c];
      const Eigen::Vector3d xt = R.transpose() * (x - Eigen::Vector3d(Tq[3], Tq[7], Tq[11]));  // x in the tip frame
      return pixel(rel.K(), to_camera(rel, xt));
    };
    const Eigen::MatrixXd J = kernel(rel, chain, q, x, VisualCase::eye_in_hand);
    std::vector<double> steps(chain.dof(), 1e-6);
    for (std::size_t j = 0; j < chain.dof(); ++j)
      if (chain.is_prismatic(j)) steps[j] = 1e-6 * s;
    const Eigen::MatrixXd fd = central(pix, q, steps);
    EXPECT_LT((J - fd).cwiseAbs().maxCoeff(), 1e-7 * fd.cwiseAbs().maxCoeff()) << "J\n" << J << "\nfd\n" << fd;
  }
}

TEST(ControlVisualJacobian, KernelEqualsMultivectorForm113) {
  // The fast kernel against (113) term by term with the Multivector products, both cases;
  // the printed (113) is the eye-in-hand sign.
  for (int it = 0; it < 100; ++it) {
    const Chain chain = random_chain(3, 0.3, it % 3 == 0);
    std::vector<double> q(3);
    for (auto& v : q) v = uniform(-1.5, 1.5);
    ChainData data(chain);
    forward(chain, data, q.data(), 3);
    std::vector<Multivector> lines;
    for (const auto& L : data.lines) lines.push_back(L.to_bivector().to_multivector());
    const Eigen::Vector3d x = rand3(0.5);
    const Camera cam = random_camera(x + Eigen::Vector3d(0.2, 0.3, -1.2), x);
    for (VisualCase c : {VisualCase::eye_in_hand, VisualCase::eye_to_hand}) {
      double Jk[6], Jr[6];
      visual_jacobian(cam, data.lines.data(), 3, x, c, Jk);
      visual_jacobian_reference(cam, lines, x, c, Jr);
      double mx = 0;
      for (double v : Jr) mx = std::max(mx, std::abs(v));
      for (int k = 0; k < 6; ++k) EXPECT_NEAR(Jk[k], Jr[k], 1e-12 * mx);
    }
    double Jin[6], Jout[6];
    visual_jacobian(cam, data.lines.data(), 3, x, VisualCase::eye_in_hand, Jin);
    visual_jacobian(cam, data.lines.data(), 3, x, VisualCase::eye_to_hand, Jout);
    for (int k = 0; k < 6; ++k) EXPECT_EQ(Jin[k], -Jout[k]);  // relative motion: opposite signs
  }
}

TEST(ControlVisualJacobian, Eq113AsPrintedFailsEyeToHand) {
  // The printed (113) (sign +) against FD for a fixed camera and a moving point: opposite sign.
  const Chain chain = random_chain(3, 0.3, false);
  const std::vector<double> q{0.3, -0.4, 0.5};
  const Eigen::Vector3d x_tip(0.05, 0.02, 0.1);
  const Eigen::Vector3d xw = tip_point(chain, q, x_tip);
  const Camera cam = random_camera(xw + Eigen::Vector3d(0.3, 0.4, -1.3), xw);
  ChainData data(chain);
  forward(chain, data, q.data(), 3);
  std::vector<Multivector> lines;
  for (const auto& L : data.lines) lines.push_back(L.to_bivector().to_multivector());
  double printed[6];
  visual_jacobian_reference(cam, lines, xw, VisualCase::eye_in_hand, printed);  // the printed sign
  const Eigen::MatrixXd fd = central([&](const std::vector<double>& qq) {
    return pixel(cam.K(), to_camera(cam, tip_point(chain, qq, x_tip)));
  }, q, {1e-6, 1e-6, 1e-6});
  for (int r = 0; r < 2; ++r)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(printed[3 * r + j], -fd(r, j), 1e-7 * fd.cwiseAbs().maxCoeff());
}

/// ViSP's vpFeaturePoint interaction matrix, written out (Chaumette & Hutchinson 2006, eq 11).
Eigen::Matrix<double, 2, 6> visp_L(double x, double y, double Z) {
  Eigen::Matrix<double, 2, 6> L;
  L << -1 / Z, 0, x / Z, x * y, -(1 + x * x), y, 0, -1 / Z, y / Z, 1 + y * y, -x * y, -x;
  return L;
}

TEST(ControlVisualJacobian, HeadEqualsInteractionMatrixTimesCameraTwist) {
  // Eye-in-hand on the stereo head: (4,2) against K L(x, y, Z) V_c, where V_c is the camera
  // twist of each joint built from the PanTilt's geometry: omega = axis, v = axis x (c - p_axis),
  // both in camera axes.  To 1e-12 relative.
  for (int it = 0; it < 200; ++it) {
    const double s = it % 2 ? 1.0 : 1000.0;
    const PanTilt pt(0.3 * s, 0.05 * s);
    const Camera K = Camera(cv::Matx33d(uniform(500, 800), uniform(-1, 1), 320, 0, uniform(500, 800), 240, 0, 0, 1), {},
                            cv::Matx33d::eye(), Eigen::Vector3d(0, 0, 0));
    const StereoHead head(pt, 0.12 * s, K);
    const double q[2] = {uniform(-3, 3), uniform(-1.4, 1.4)};
    double T[16];
    pt.fk(q, T);  // the camera frame from the IK layer
    Eigen::Matrix3d Rwc;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) Rwc(r, c) = T[4 * r + c];
    const Eigen::Vector3d o(T[3], T[7], T[11]);
    const Eigen::Vector3d x = o + Rwc * Eigen::Vector3d(uniform(-0.3, 0.3), uniform(-0.3, 0.3), uniform(0.5, 2.0)) * s;
    const Eigen::Matrix<double, 4, 2> J = head.visual_jacobian(q, x);
    // Joint axes: pan = +y through the origin; tilt = R_y(pan) e1 through (0, h, 0).
    const Eigen::Vector3d a1(0, 1, 0), p1(0, 0, 0);
    const Eigen::Vector3d a2(std::cos(q[0]), 0, -std::sin(q[0])), p2(0, 0.3 * s, 0);
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector3d c = o + (k == 0 ? -0.5 : 0.5) * 0.12 * s * Rwc.col(0);
      const Eigen::Vector3d xc = Rwc.transpose() * (x - c);
      const double xn = xc[0] / xc[2], yn = xc[1] / xc[2], Z = xc[2];
      Eigen::Matrix<double, 6, 2> Vc;
      Vc.col(0) << Rwc.transpose() * a1.cross(c - p1), Rwc.transpose() * a1;
      Vc.col(1) << Rwc.transpose() * a2.cross(c - p2), Rwc.transpose() * a2;
      Eigen::Matrix2d Kb;
      Kb << K.K()(0, 0), K.K()(0, 1), 0, K.K()(1, 1);
      const Eigen::Matrix2d ref = Kb * visp_L(xn, yn, Z) * Vc;
      const Eigen::Matrix2d got = J.block<2, 2>(2 * k, 0);
      EXPECT_LT((got - ref).cwiseAbs().maxCoeff(), 1e-12 * ref.cwiseAbs().maxCoeff()) << "got\n" << got << "\nref\n" << ref;
    }
  }
}

TEST(ControlVisualJacobian, HeadMatchesFiniteDifferencesOfTheRig) {
  const StereoHead head;
  for (int it = 0; it < 50; ++it) {
    const std::vector<double> q{uniform(-3, 3), uniform(-1.4, 1.4)};
    const Eigen::Vector3d x = head.fixation_point(q.data(), uniform(0.5, 2.0)) + rand3(0.2);
    const Eigen::Matrix<double, 4, 2> J = head.visual_jacobian(q.data(), x);
    for (int k = 0; k < 2; ++k) {
      const Eigen::MatrixXd fd = central([&](const std::vector<double>& qq) {
        const StereoRig r = head.rig(qq.data());
        double uv[2];
        (k == 0 ? r.left() : r.right()).project(x.data(), 1, uv);
        return Eigen::Vector2d(uv[0], uv[1]);
      }, q, {1e-6, 1e-6});
      EXPECT_LT((J.block<2, 2>(2 * k, 0) - fd).cwiseAbs().maxCoeff(), 1e-7 * fd.cwiseAbs().maxCoeff());
    }
  }
}

TEST(ControlVisualJacobian, BadInput) {
  const Camera cam;  // identity: the focal plane is z = 0
  const LineBivector L = kin::line_bivector(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 1, 0));
  double J[2];
  EXPECT_THROW(visual_jacobian(cam, &L, 1, Eigen::Vector3d(1, 0, 0), VisualCase::eye_to_hand, J), std::domain_error);
  EXPECT_THROW(visual_jacobian(cam, &L, 1, Eigen::Vector3d(NAN, 0, 1), VisualCase::eye_to_hand, J),
               std::invalid_argument);
  EXPECT_THROW((void)image_velocity(cam, up(1, 0, 0), basis::e1), std::domain_error);
  EXPECT_THROW((void)visual_case_from_string("eye"), std::invalid_argument);
  const StereoHead head;
  const double q[2] = {NAN, 0};
  EXPECT_THROW((void)head.visual_jacobian(q, Eigen::Vector3d(0, 0, 1)), std::invalid_argument);
  EXPECT_THROW((void)head.rig(q), std::invalid_argument);
}

}  // namespace
}  // namespace cgakin

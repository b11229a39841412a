#include "engine/core/camera.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

namespace sgf {
namespace {

const CameraIntrinsics kCam{640, 480, 585.0, 580.0, 320.0, 240.0};

TEST(CameraTest, ProjectBackprojectRoundTrip) {
    for (double u : {0.0, 17.25, 320.0, 639.0}) {
        for (double v : {0.0, 100.5, 479.0}) {
            const Eigen::Vector3d p = kCam.Backproject(u, v, 2.5);
            EXPECT_DOUBLE_EQ(p.z(), 2.5);
            const Eigen::Vector2d uv = kCam.Project(p);
            EXPECT_NEAR(uv.x(), u, 1e-9);
            EXPECT_NEAR(uv.y(), v, 1e-9);
        }
    }
}

TEST(CameraTest, BackprojectKnownValues) {
    const Eigen::Vector3d p = kCam.Backproject(320.0 + 585.0, 240.0 - 58.0, 2.0);
    EXPECT_DOUBLE_EQ(p.x(), 2.0);
    EXPECT_DOUBLE_EQ(p.y(), -0.2);
}

TEST(CameraTest, KMatrix) {
    const Eigen::Matrix3d K = kCam.K();
    EXPECT_EQ(K(0, 0), 585.0);
    EXPECT_EQ(K(1, 1), 580.0);
    EXPECT_EQ(K(0, 2), 320.0);
    EXPECT_EQ(K(1, 2), 240.0);
    EXPECT_EQ(K(2, 2), 1.0);
    EXPECT_EQ(K(1, 0), 0.0);
}

TEST(CameraTest, ResizedHalvesAboutPixelCorner) {
    const CameraIntrinsics half = kCam.Resized(320, 240);
    EXPECT_EQ(half.width, 320);
    EXPECT_EQ(half.height, 240);
    EXPECT_DOUBLE_EQ(half.fx, 292.5);
    EXPECT_DOUBLE_EQ(half.fy, 290.0);
    EXPECT_DOUBLE_EQ(half.cx, (320.0 + 0.5) * 0.5 - 0.5);
    EXPECT_DOUBLE_EQ(half.cy, (240.0 + 0.5) * 0.5 - 0.5);
    // A 3D point projects to corresponding positions in both images.
    const Eigen::Vector3d p(0.3, -0.2, 1.7);
    const Eigen::Vector2d a = kCam.Project(p), b = half.Project(p);
    EXPECT_NEAR((a.x() + 0.5) * 0.5 - 0.5, b.x(), 1e-9);
    EXPECT_NEAR((a.y() + 0.5) * 0.5 - 0.5, b.y(), 1e-9);
    // Round trip back to the original size.
    EXPECT_TRUE(half.Resized(640, 480) == kCam);
}

TEST(CameraTest, IsValid) {
    EXPECT_TRUE(kCam.IsValid());
    CameraIntrinsics c = kCam;
    c.fx = 0.0;
    EXPECT_FALSE(c.IsValid());
    c = kCam;
    c.fy = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(c.IsValid());
    c = kCam;
    c.width = 0;
    EXPECT_FALSE(c.IsValid());
    c = kCam;
    c.cx = std::numeric_limits<double>::infinity();
    EXPECT_FALSE(c.IsValid());
    EXPECT_FALSE(CameraIntrinsics{}.IsValid());
}

Eigen::Matrix4d Rigid() {
    Pose T = Pose::Identity();
    T.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
    T.translation() = Eigen::Vector3d(1, -2, 0.5);
    return T.matrix();
}

TEST(CameraTest, CheckRigidAcceptsRigid) {
    EXPECT_FALSE(CheckRigid(Rigid()).has_value());
    EXPECT_FALSE(CheckRigid(Eigen::Matrix4d::Identity()).has_value());
    // Float noise within tolerance is accepted.
    Eigen::Matrix4d T = Rigid();
    T(0, 0) += 1e-5;
    EXPECT_FALSE(CheckRigid(T).has_value());
}

TEST(CameraTest, CheckRigidRejections) {
    Eigen::Matrix4d T = Rigid();
    T(1, 2) = std::numeric_limits<double>::quiet_NaN();
    ASSERT_TRUE(CheckRigid(T).has_value());
    EXPECT_NE(CheckRigid(T)->find("non-finite"), std::string::npos);

    T = Rigid();
    T(0, 3) = -std::numeric_limits<double>::infinity();
    EXPECT_NE(CheckRigid(T).value_or("").find("non-finite"), std::string::npos);

    EXPECT_NE(CheckRigid(Eigen::Matrix4d::Zero()).value_or("").find("all zeros"),
              std::string::npos);

    T = Rigid();
    T(3, 0) = 0.5;
    EXPECT_NE(CheckRigid(T).value_or("").find("last row"), std::string::npos);

    T = Rigid();
    T.topLeftCorner<3, 3>() *= 2.0;  // scaled
    EXPECT_NE(CheckRigid(T).value_or("").find("orthonormal"), std::string::npos);

    T = Eigen::Matrix4d::Identity();
    T(2, 2) = -1.0;  // mirror
    EXPECT_NE(CheckRigid(T).value_or("").find("reflection"), std::string::npos);
}

TEST(CameraTest, ToPoseReorthonormalises) {
    Eigen::Matrix4d T = Rigid();
    T(0, 1) += 5e-4;
    ASSERT_FALSE(CheckRigid(T).has_value());
    const Pose P = ToPose(T);
    const Eigen::Matrix3d R = P.linear();
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_TRUE(P.translation().isApprox(Eigen::Vector3d(1, -2, 0.5)));
    EXPECT_LT((P.matrix() - T).cwiseAbs().maxCoeff(), 1e-3);
}

}  // namespace
}  // namespace sgf

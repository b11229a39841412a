#pragma once
/// Mesh primitives for the scene generator (boxes, elliptic frusta, discs, rings, basins,
/// zig-zag panels), every surface subdivided to about `cell_m` so vertex colours can carry a
/// texture, plus the quarter-turn placements that put local geometry into the world.
/// Triangles wind counter-clockwise seen from the side their normals point to.

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/render/render_types.h"
#include "engine/synth/material.h"
#include "engine/synth/scene.h"

namespace sgf::synth {

/// Faces of an axis-aligned box, as bit flags.
enum BoxFace : unsigned {
    kFaceXNeg = 1u,
    kFaceXPos = 2u,
    kFaceYNeg = 4u,
    kFaceYPos = 8u,
    kFaceZNeg = 16u,
    kFaceZPos = 32u,
};

/// The box [x0,x1] x [y0,y1] x [z0,z1], metres.
inline Eigen::AlignedBox3f BoxOf(float x0, float y0, float z0, float x1, float y1, float z1) {
    return Eigen::AlignedBox3f(Eigen::Vector3f(x0, y0, z0), Eigen::Vector3f(x1, y1, z1));
}
/// The box centred at (cx, cy) with half sizes hx, hy, from z0 to z1, metres.
inline Eigen::AlignedBox3f BoxAt(float cx, float cy, float hx, float hy, float z0, float z1) {
    return BoxOf(cx - hx, cy - hy, z0, cx + hx, cy + hy, z1);
}

/// Builds one render::Mesh (positions, normals, colours; ids are set when placed).
class MeshBuilder {
public:
    /// `cell_m`: target edge length of the subdivision, metres.
    explicit MeshBuilder(float cell_m) : cell_m_(cell_m) {}

    /// The parallelogram origin + [0,1] u + [0,1] v with normal `normal` (unit), subdivided
    /// unless `subdivide` is false.
    void Quad(const Eigen::Vector3f& origin, const Eigen::Vector3f& u, const Eigen::Vector3f& v,
              const Eigen::Vector3f& normal, const Material& material, bool subdivide = true);
    /// An axis-aligned box; faces in `coarse` are one quad, faces in `skip` are left out.
    void Box(const Eigen::AlignedBox3f& box, const Material& material, unsigned coarse = kFaceZNeg,
             unsigned skip = 0);
    /// A frustum with elliptic sections from `base` to `top` (radii along the section axes,
    /// which are x and y for a vertical axis), optionally capped, normals outward (inward:
    /// pointing to the axis, for cavities).
    void Frustum(const Eigen::Vector3f& base, const Eigen::Vector3f& top,
                 const Eigen::Vector2f& r_base, const Eigen::Vector2f& r_top,
                 const Material& material, bool cap_base = true, bool cap_top = true,
                 bool inward = false);
    /// A cylinder: a frustum with equal radii `r` (circular).
    void Cylinder(const Eigen::Vector3f& base, const Eigen::Vector3f& top, float r,
                  const Material& material, bool caps = true);
    /// A horizontal elliptic ring between radii `r_in` and `r_out` around `centre`, facing up
    /// (or down).
    void Ring(const Eigen::Vector3f& centre, const Eigen::Vector2f& r_in,
              const Eigen::Vector2f& r_out, const Material& material, bool up = true);
    /// An open-top elliptic basin whose rim (radius `r_top`, wall `wall_m`) is at `top_centre`,
    /// `depth_m` deep: outer wall, rim, inner wall and inner bottom.
    void Basin(const Eigen::Vector3f& top_centre, const Eigen::Vector2f& r_top, float depth_m,
               float wall_m, const Material& outer, const Material& inner);
    /// A pleated vertical panel along x from x0 to x1 and z0 to z1, zig-zagging in y between
    /// `y_m` and `y_m + depth_m` every `fold_m`, normals towards +y (both sides if
    /// `double_sided`, the back 5 mm behind the front).
    void ZigZag(float x0, float x1, float z0, float z1, float y_m, float depth_m, float fold_m,
                const Material& material, bool double_sided);

    bool empty() const { return mesh_.indices.empty(); }
    /// The mesh built so far; the builder is empty afterwards.
    render::Mesh Take();
    /// The closed primitives built so far (boxes, frusta with both caps, outward), with their
    /// triangle ranges in the mesh; emptied by Take too, so take these first.
    std::vector<Solid> Solids() const { return solids_; }

private:
    int Cells(float length_m) const;
    int Segments(float radius_m) const;
    std::uint32_t Vertex(const Eigen::Vector3f& p, const Eigen::Vector3f& n, const Material& m);
    void Triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c);
    void Disc(const Eigen::Vector3f& centre, const Eigen::Vector3f& e1, const Eigen::Vector3f& e2,
              const Eigen::Vector2f& r, const Eigen::Vector3f& normal, const Material& m);

    std::uint32_t TriangleCount() const {
        return static_cast<std::uint32_t>(mesh_.indices.size() / 3);
    }

    float cell_m_;
    render::Mesh mesh_;
    std::vector<Solid> solids_;
};

/// A rotation about z by quarter turns (exact) followed by a translation, metres.
struct Placement {
    int quarter_turns = 0;                               ///< 0..3, counter-clockwise
    Eigen::Vector3f offset_m = Eigen::Vector3f::Zero();  ///< translation, metres
};

/// `v` rotated by `quarter_turns` x 90 degrees about z (exact).
Eigen::Vector3f RotateQuarter(const Eigen::Vector3f& v, int quarter_turns);
/// The point `p` placed by `placement`.
Eigen::Vector3f Apply(const Placement& placement, const Eigen::Vector3f& p);
/// The box placed by `placement` (exact: quarter turns keep boxes axis-aligned).
Eigen::AlignedBox3f Apply(const Placement& placement, const Eigen::AlignedBox3f& box);
/// `outer` after `inner`: a child placed in its parent's frame.
Placement Compose(const Placement& outer, const Placement& inner);
/// Places a mesh: positions and normals.
void Transform(const Placement& placement, render::Mesh* mesh);
/// The quarter turns taking +x to the axis-aligned unit vector `dir`.
int QuarterTurnsOf(const Eigen::Vector2f& dir);

}  // namespace sgf::synth

#pragma once
// A CPU renderer for textured planar facets with a z-buffer: each facet is a polygon on a plane,
// its texture mapped by the exact plane-to-image homography (cv::warpPerspective with bilinear
// sub-pixel sampling from a mip level matched to the on-screen scale), anti-aliased edges from a
// sub-pixel coverage mask, Lambertian shading. Needs no display and no GPU.
#include "hw/sim/texture_set.h"

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include <cstdint>
#include <vector>

namespace heft::hw::sim {

// Points origin + s*u + t*v; `polygon` lists (s, t) vertices (the unit square for a quad).
// The texture region maps onto s, t in [0, 1] (s right, t down as seen from the front); the
// front side is where v x u points, and only the front is drawn.
struct Facet {
    Eigen::Vector3d origin, u, v;
    std::vector<Eigen::Vector2d> polygon;
    TextureSlot texture;
    uint16_t surface = 0;
    double albedo = 1.0;
    // Texture contrast: 1 shows the texture as it is; less washes it towards `tint` (BGR).
    double contrast = 1.0;
    cv::Vec3f tint{128, 128, 128};
    // Tiles of one larger quad: coverage grows by a pixel so that shared edges show no seams
    // (the texture mapping continues across the edge, so the overlap draws the right texels).
    bool seamless = false;
    // Backdrops (wall, table top) are drawn before everything else, so that the anti-aliased
    // edges of objects and posters blend over them rather than over the empty background.
    bool backdrop = false;
};

struct PinholeCamera {
    Eigen::Matrix3d R_cw = Eigen::Matrix3d::Identity();  // X_cam = R_cw X_world + t_cw
    Eigen::Vector3d t_cw = Eigen::Vector3d::Zero();
    double fx = 500, fy = 500, cx = 319.5, cy = 239.5;
    cv::Size size{640, 480};
    // A camera at `position` looking at `target`, world z up; OpenCV axes (x right, y down, z forward).
    static PinholeCamera lookAt(const Eigen::Vector3d& position, const Eigen::Vector3d& target, double fx, double fy,
                                double cx, double cy, cv::Size size);
    Eigen::Vector3d position() const { return -R_cw.transpose() * t_cw; }
};

struct Lighting {
    Eigen::Vector3d direction = Eigen::Vector3d(-0.3, -0.6, 0.75).normalized();  // towards the light, world
    double ambient = 0.45;
    double diffuse = 0.6;
    double gain = 1.0;  // global exposure / illumination factor of this frame
};

struct RenderOutput {
    cv::Mat colour;  // CV_32FC3, 0..255
    cv::Mat depth;   // CV_32FC1 metres along the optical axis, +inf where nothing was drawn
    cv::Mat labels;  // CV_16UC1 surface ids (only when requested)
};

// What drawing one facet into one camera's image needs that changes only when the facet or the
// camera moves: its pixel box, its texture warped into the box and its sub-pixel coverage. The
// light is applied when the facet is blended, so a raster serves every frame.
struct FacetRaster {
    bool ready = false;    // computed
    bool visible = false;  // faces the camera and covers a pixel
    cv::Rect box;
    cv::Mat patch;  // CV_8UC3 texels warped into box
    cv::Mat mask;   // CV_8UC1 coverage, anti-aliased
};

class Renderer {
public:
    explicit Renderer(const TextureSet& textures) : textures_(textures) {}
    // Draws the facets back to front with a depth test; `withLabels` also fills out.labels.
    // `fixed`, when given, keeps the rasters of facets [0, fixed->size()), which the caller
    // promises do not move between calls with this camera (the scene's static part): the same
    // image as without it, without warping their textures again.
    void render(const std::vector<Facet>& facets, const PinholeCamera& camera, const Lighting& light,
                const cv::Vec3f& backgroundColour, bool withLabels, RenderOutput& out,
                std::vector<FacetRaster>* fixed = nullptr) const;

private:
    FacetRaster rasterise(const Facet& f, const PinholeCamera& cam) const;
    void blend(const Facet& f, const FacetRaster& raster, const PinholeCamera& cam, const Lighting& light,
               bool withLabels, RenderOutput& out) const;
    const TextureSet& textures_;
};

// Convenience builders (all with outward normals).
// A w x h rectangle centred at `centre`, facing `normal`, with its texture's up along `up`.
Facet makeQuad(const Eigen::Vector3d& centre, const Eigen::Vector3d& normal, const Eigen::Vector3d& up, double w,
               double h, TextureSlot tex, uint16_t surface);
// A large quad as nu x nv tiles, each with its own mip level (near and far parts of a slanted
// table differ in on-screen scale).
void addSubdividedQuad(std::vector<Facet>& out, const Facet& quad, int nu, int nv);
// The six faces of a box with the given axes (unit, orthogonal) and half extents.
void addBox(std::vector<Facet>& out, const Eigen::Vector3d& centre, const Eigen::Matrix3d& axes,
            const Eigen::Vector3d& halfExtents, const std::vector<TextureSlot>& faceTextures,
            const std::vector<uint16_t>& faceSurfaces);
// Turns facets [from, end) by R about `pivot` (a rigid part of the scene that moves as one).
void turnFacets(std::vector<Facet>& facets, size_t from, const Eigen::Matrix3d& R, const Eigen::Vector3d& pivot);
// A vertical-axis cylinder as `segments` strips wrapping one texture, plus two caps.
void addCylinder(std::vector<Facet>& out, const Eigen::Vector3d& baseCentre, double radius, double height,
                 int segments, TextureSlot side, TextureSlot cap, uint16_t sideSurface, uint16_t capSurface);

}  // namespace heft::hw::sim

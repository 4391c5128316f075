#include "hw/sim/renderer.h"

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace heft::hw::sim {

PinholeCamera PinholeCamera::lookAt(const Eigen::Vector3d& position, const Eigen::Vector3d& target, double fx,
                                    double fy, double cx, double cy, cv::Size size) {
    Eigen::Vector3d forward = (target - position).normalized();
    Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
    Eigen::Vector3d down = forward.cross(right);
    PinholeCamera c;
    c.R_cw.row(0) = right.transpose();
    c.R_cw.row(1) = down.transpose();
    c.R_cw.row(2) = forward.transpose();
    c.t_cw = -c.R_cw * position;
    c.fx = fx, c.fy = fy, c.cx = cx, c.cy = cy, c.size = size;
    return c;
}

namespace {

constexpr double kNear_m = 0.02;

// Sutherland-Hodgman against the plane z = kNear_m.
std::vector<Eigen::Vector3d> clipNear(const std::vector<Eigen::Vector3d>& poly) {
    std::vector<Eigen::Vector3d> out;
    for (size_t i = 0; i < poly.size(); ++i) {
        const auto& a = poly[i];
        const auto& b = poly[(i + 1) % poly.size()];
        bool ina = a.z() >= kNear_m, inb = b.z() >= kNear_m;
        if (ina) out.push_back(a);
        if (ina != inb) out.push_back(a + (b - a) * ((kNear_m - a.z()) / (b.z() - a.z())));
    }
    return out;
}

Eigen::Vector3d facetCentroid(const Facet& f) {
    Eigen::Vector2d st = Eigen::Vector2d::Zero();
    for (const auto& p : f.polygon) st += p;
    st /= double(std::max<size_t>(1, f.polygon.size()));
    return f.origin + st.x() * f.u + st.y() * f.v;
}

}  // namespace

void Renderer::render(const std::vector<Facet>& facets, const PinholeCamera& camera, const Lighting& light,
                      const cv::Vec3f& background, bool withLabels, RenderOutput& out,
                      std::vector<FacetRaster>* fixed) const {
    out.colour.create(camera.size, CV_32FC3);
    out.colour.setTo(cv::Scalar(background[0], background[1], background[2]) * light.gain);
    out.depth.create(camera.size, CV_32FC1);
    out.depth.setTo(std::numeric_limits<float>::infinity());
    if (withLabels) {
        out.labels.create(camera.size, CV_16UC1);
        out.labels.setTo(0);
    }
    // Back to front, so that anti-aliased edges blend over what lies behind them.
    std::vector<double> dist(facets.size());
    Eigen::Vector3d eye = camera.position();
    for (size_t i = 0; i < facets.size(); ++i) dist[i] = (facetCentroid(facets[i]) - eye).norm();
    std::vector<size_t> order(facets.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        if (facets[a].backdrop != facets[b].backdrop) return facets[a].backdrop;
        return dist[a] > dist[b];
    });
    for (size_t i : order) {
        if (fixed && i < fixed->size()) {
            FacetRaster& raster = (*fixed)[i];
            if (!raster.ready) raster = rasterise(facets[i], camera);
            blend(facets[i], raster, camera, light, withLabels, out);
        } else {
            blend(facets[i], rasterise(facets[i], camera), camera, light, withLabels, out);
        }
    }
}

FacetRaster Renderer::rasterise(const Facet& f, const PinholeCamera& cam) const {
    FacetRaster out;
    out.ready = true;
    const Eigen::Matrix3d& R = cam.R_cw;
    Eigen::Vector3d o = R * f.origin + cam.t_cw, u = R * f.u, v = R * f.v;
    Eigen::Vector3d n = R * f.v.cross(f.u).normalized();
    double planeD = n.dot(o);  // n . X = planeD on the facet; < 0 when the front faces the camera
    if (planeD >= -1e-9) return out;

    std::vector<Eigen::Vector3d> poly;
    poly.reserve(f.polygon.size());
    // On-screen scale at the facet's centre: pixels per unit of s and of t.
    Eigen::Vector2d c(0, 0);
    for (const auto& st : f.polygon) c += st;
    c /= double(f.polygon.size());
    auto project = [&](const Eigen::Vector2d& st) {
        Eigen::Vector3d p = o + st.x() * u + st.y() * v;
        return Eigen::Vector2d(cam.fx * p.x() / p.z(), cam.fy * p.y() / p.z());
    };
    const double eps = 0.01;
    double du = 1e-6, dv = 1e-6;
    if ((o + c.x() * u + c.y() * v).z() > kNear_m) {
        Eigen::Vector2d pc = project(c);
        du = std::max(du, (project(c + Eigen::Vector2d(eps, 0)) - pc).norm() / eps);
        dv = std::max(dv, (project(c + Eigen::Vector2d(0, eps)) - pc).norm() / eps);
    }
    Eigen::Vector2d margin(0, 0);
    if (f.seamless) margin = Eigen::Vector2d(1.5 / du, 1.5 / dv);
    for (const auto& st : f.polygon) {
        // Grow about a pixel outwards from the polygon's centre (the unit square for tiles).
        Eigen::Vector2d g = st + Eigen::Vector2d(st.x() < 0.5 ? -margin.x() : margin.x(),
                                                 st.y() < 0.5 ? -margin.y() : margin.y());
        poly.push_back(o + g.x() * u + g.y() * v);
    }
    poly = clipNear(poly);
    if (poly.size() < 3) return out;
    std::vector<cv::Point2d> img;
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (const auto& p : poly) {
        cv::Point2d q(cam.fx * p.x() / p.z() + cam.cx, cam.fy * p.y() / p.z() + cam.cy);
        img.push_back(q);
        x0 = std::min(x0, q.x), y0 = std::min(y0, q.y), x1 = std::max(x1, q.x), y1 = std::max(y1, q.y);
    }
    cv::Rect box(int(std::floor(x0)) - 1, int(std::floor(y0)) - 1, 0, 0);
    box.width = int(std::ceil(x1)) + 2 - box.x;
    box.height = int(std::ceil(y1)) + 2 - box.y;
    box &= cv::Rect(0, 0, cam.size.width, cam.size.height);
    if (box.empty()) return out;

    // Mip level from the most minified direction (about one texel per pixel along it), so that
    // slanted surfaces do not alias into patterns that differ between the two views.
    const TextureSlot& tex = f.texture;
    double texelsPerPixel = std::max(tex.region.width / std::max(du, 1e-6), tex.region.height / std::max(dv, 1e-6));
    int level = texelsPerPixel > 1 ? int(std::floor(std::log2(texelsPerPixel))) : 0;
    level = std::min(level, textures_.levelCount(tex.image) - 1);
    const cv::Mat& texture = textures_.level(tex.image, level);
    double scale = std::ldexp(1.0, level);

    // Texel (a, b) of this level -> (s, t) -> camera point -> pixel, shifted into the box.
    Eigen::Matrix3d A;
    A << scale / tex.region.width, 0, -tex.region.x / tex.region.width, 0, scale / tex.region.height,
        -tex.region.y / tex.region.height, 0, 0, 1;
    Eigen::Matrix3d M;
    M.col(0) = u, M.col(1) = v, M.col(2) = o;
    Eigen::Matrix3d K;
    K << cam.fx, 0, cam.cx - box.x, 0, cam.fy, cam.cy - box.y, 0, 0, 1;
    Eigen::Matrix3d H = K * M * A;
    cv::Mat Hcv(3, 3, CV_64F);
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) Hcv.at<double>(r, c) = H(r, c);
    cv::Mat& patch = out.patch;
    cv::warpPerspective(texture, patch, Hcv, box.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);

    // Sub-pixel coverage (4 fractional bits) with anti-aliased edges.
    cv::Mat& mask = out.mask;
    mask = cv::Mat::zeros(box.size(), CV_8UC1);
    std::vector<cv::Point> fixedPts;
    for (const auto& q : img)
        fixedPts.emplace_back(int(std::lround((q.x - box.x) * 16)), int(std::lround((q.y - box.y) * 16)));
    const cv::Point* pts = fixedPts.data();
    int npts = int(fixedPts.size());
    cv::fillPoly(mask, &pts, &npts, 1, cv::Scalar(255), cv::LINE_AA, 4);
    out.box = box;
    out.visible = true;
    return out;
}

void Renderer::blend(const Facet& f, const FacetRaster& raster, const PinholeCamera& cam, const Lighting& light,
                     bool withLabels, RenderOutput& out) const {
    if (!raster.visible) return;
    const Eigen::Matrix3d& R = cam.R_cw;
    const Eigen::Vector3d o = R * f.origin + cam.t_cw;
    const Eigen::Vector3d nWorld = f.v.cross(f.u).normalized();
    const Eigen::Vector3d n = R * nWorld;
    const double planeD = n.dot(o);
    const cv::Rect& box = raster.box;
    const cv::Mat& patch = raster.patch;
    const cv::Mat& mask = raster.mask;
    double shade = f.albedo * (light.ambient + light.diffuse * std::max(0.0, nWorld.dot(light.direction))) * light.gain;
    // 1/Z is affine in the pixel coordinates on a plane.
    double ia = n.x() / cam.fx / planeD, ib = n.y() / cam.fy / planeD;
    double ic = (n.z() - n.x() * cam.cx / cam.fx - n.y() * cam.cy / cam.fy) / planeD;
    const float k = float(shade * f.contrast);
    const cv::Vec3f t = f.tint * float(shade * (1.0 - f.contrast));
    for (int y = 0; y < box.height; ++y) {
        const uint8_t* m = mask.ptr<uint8_t>(y);
        const cv::Vec3b* src = patch.ptr<cv::Vec3b>(y);
        cv::Vec3f* dst = out.colour.ptr<cv::Vec3f>(y + box.y) + box.x;
        float* zb = out.depth.ptr<float>(y + box.y) + box.x;
        uint16_t* lb = withLabels ? out.labels.ptr<uint16_t>(y + box.y) + box.x : nullptr;
        double gy = y + box.y;
        for (int x = 0; x < box.width; ++x) {
            if (!m[x]) continue;
            double invZ = ia * (x + box.x) + ib * gy + ic;
            if (invZ <= 0) continue;
            float z = float(1.0 / invZ);
            // A small tolerance lets coplanar tiles of one surface overdraw each other's
            // anti-aliased borders instead of leaving seams.
            if (z > zb[x] * 1.00001f) continue;
            float alpha = m[x] * (1.0f / 255.0f);
            cv::Vec3f c(src[x][0] * k + t[0], src[x][1] * k + t[1], src[x][2] * k + t[2]);
            dst[x] = alpha * c + (1.0f - alpha) * dst[x];
            if (m[x] >= 128) {
                zb[x] = z;
                if (lb) lb[x] = f.surface;
            }
        }
    }
}

Facet makeQuad(const Eigen::Vector3d& centre, const Eigen::Vector3d& normal, const Eigen::Vector3d& up, double w,
               double h, TextureSlot tex, uint16_t surface) {
    Eigen::Vector3d nrm = normal.normalized();
    Eigen::Vector3d upo = (up - up.dot(nrm) * nrm).normalized();
    Eigen::Vector3d right = upo.cross(nrm);
    Facet f;
    f.origin = centre - right * (w / 2) + upo * (h / 2);
    f.u = right * w;
    f.v = -upo * h;
    f.polygon = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    f.texture = tex;
    f.surface = surface;
    return f;
}

void addSubdividedQuad(std::vector<Facet>& out, const Facet& quad, int nu, int nv) {
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            Facet f = quad;
            f.origin = quad.origin + quad.u * (double(i) / nu) + quad.v * (double(j) / nv);
            f.u = quad.u / nu;
            f.v = quad.v / nv;
            f.seamless = true;
            f.texture.region = cv::Rect2d(quad.texture.region.x + quad.texture.region.width * i / nu,
                                          quad.texture.region.y + quad.texture.region.height * j / nv,
                                          quad.texture.region.width / nu, quad.texture.region.height / nv);
            out.push_back(f);
        }
}

void addBox(std::vector<Facet>& out, const Eigen::Vector3d& c, const Eigen::Matrix3d& axes, const Eigen::Vector3d& he,
            const std::vector<TextureSlot>& tex, const std::vector<uint16_t>& surf) {
    // Faces: +x, -x, +y, -y, +z, -z. Side faces keep the box's z axis up.
    for (int i = 0; i < 6; ++i) {
        int axis = i / 2;
        double sign = (i % 2 == 0) ? 1.0 : -1.0;
        Eigen::Vector3d n = axes.col(axis) * sign;
        Eigen::Vector3d up = axis == 2 ? axes.col(1) : axes.col(2);
        int wAxis = axis == 0 ? 1 : 0;
        int hAxis = axis == 2 ? 1 : 2;
        out.push_back(makeQuad(c + n * he[axis], n, up, 2 * he[wAxis], 2 * he[hAxis], tex[i % tex.size()],
                               surf[i % surf.size()]));
    }
}

void turnFacets(std::vector<Facet>& facets, size_t from, const Eigen::Matrix3d& R, const Eigen::Vector3d& pivot) {
    for (size_t i = from; i < facets.size(); ++i) {
        Facet& f = facets[i];
        f.origin = pivot + R * (f.origin - pivot);
        f.u = R * f.u;
        f.v = R * f.v;
    }
}

void addCylinder(std::vector<Facet>& out, const Eigen::Vector3d& base, double r, double h, int segments,
                 TextureSlot side, TextureSlot cap, uint16_t sideSurface, uint16_t capSurface) {
    const double kTwoPi = 2 * M_PI;
    for (int k = 0; k < segments; ++k) {
        double a0 = kTwoPi * k / segments, a1 = kTwoPi * (k + 1) / segments;
        Eigen::Vector3d p0 = base + r * Eigen::Vector3d(std::cos(a0), std::sin(a0), 0);
        Eigen::Vector3d p1 = base + r * Eigen::Vector3d(std::cos(a1), std::sin(a1), 0);
        Facet f;
        f.origin = p0 + Eigen::Vector3d(0, 0, h);
        f.u = p1 - p0;
        f.v = Eigen::Vector3d(0, 0, -h);
        f.polygon = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        f.texture = side;
        f.texture.region.x = side.region.x + side.region.width * k / segments;
        f.texture.region.width = side.region.width / segments;
        f.surface = sideSurface;
        f.seamless = true;  // the strips tile one smooth surface
        out.push_back(f);
    }
    for (int top = 0; top < 2; ++top) {
        Facet f;
        double z = top ? h : 0;
        double vs = top ? -1 : 1;  // the top's v points along -y so that v x u = +z
        f.origin = base + Eigen::Vector3d(-r, -vs * r, z);
        f.u = Eigen::Vector3d(2 * r, 0, 0);
        f.v = Eigen::Vector3d(0, vs * 2 * r, 0);
        for (int k = 0; k < segments; ++k) {
            double a = kTwoPi * k / segments;
            f.polygon.emplace_back(0.5 + 0.5 * std::cos(a), 0.5 + 0.5 * std::sin(a));
        }
        f.texture = cap;
        f.surface = capSurface;
        out.push_back(f);
    }
}

}  // namespace heft::hw::sim

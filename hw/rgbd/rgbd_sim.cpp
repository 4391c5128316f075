#include "hw/rgbd/rgbd_sim.h"

#include "core/error.h"
#include "core/frame.h"

#include <opencv2/core.hpp>

#include <cmath>
#include <numeric>
#include <random>

namespace heft::hw::sim {

namespace {
constexpr uint16_t kTableSurface = 1;
constexpr uint16_t kObjectSurfaces = 100;  // object m: 100 + 10 m + face
constexpr double kKinectBaseline_m = 0.075;

uint16_t objectOfSurface(uint16_t s) { return s >= kObjectSurfaces ? uint16_t((s - kObjectSurfaces) / 10 + 1) : 0; }

// Kinect depth noise (Khoshelham & Elberink 2012; Nguyen et al. 2012): axial sigma grows with the
// square of the distance; depth comes from disparity quantised to 1/8 px.
double kinectDepth(double z, double focal, std::mt19937& rng) {
    std::normal_distribution<double> n(0.0, 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4));
    double noisy = z + n(rng);
    double disparity = focal * kKinectBaseline_m / noisy;
    disparity = std::round(disparity * 8.0) / 8.0;
    return focal * kKinectBaseline_m / disparity;
}
}  // namespace

void RgbdSimParams::bind(ParamSet& set, const std::string& prefix) {
    auto& params = *this;
    HEFT_RGBD_SIM_PARAMS(HEFT_PARAM_BIND)
    set.addGroupRule(prefix, [this] { validate(); });
}

void RgbdSimParams::validate() const {
    const std::string prefix = "rgbd_sim.";
    HEFT_RGBD_SIM_PARAMS(HEFT_PARAM_CHECK)
}

RgbdSimulator::RgbdSimulator(RgbdSimParams params, unsigned seed) : params_(std::move(params)) {
    params_.validate();
    textures_ = std::make_shared<TextureSet>(params_.textures.empty() ? TextureSet::procedural(std::max(24, params_.objects), seed)
                                                                      : TextureSet::fromFolder(params_.textures));
    tableMaterial_ = textures_->addMaterial("rgbd table", cv::Scalar(120, 135, 150), 0.35, seed + 7);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    // Objects come in pairs printed with the same artwork (a product family): the second is
    // smaller and shows a corner part of the first one's faces at the same print scale. Their
    // local appearance is the same (Local sees one a part of the other); where it lies from the
    // object's centre, their layout and outline, is not, and that is what Radial sees.
    int images = std::max(1, std::min(textures_->photoCount(), (params_.objects + 1) / 2));
    for (int m = 0; m < params_.objects; ++m) {
        RgbdObjectModel o;
        int pair = m / 2, image = pair % images;
        o.cylinder = pair % 3 == 2;
        // The part of a face's artwork the small one shows: fu x fv of it, at the corner (cu, cv).
        auto crop = [](TextureSlot t, double fu, double fv, int cu, int cv) {
            t.region = cv::Rect2d(t.region.x + t.region.width * (1 - fu) * cu, t.region.y + t.region.height * (1 - fv) * cv,
                                  t.region.width * fu, t.region.height * fv);
            return t;
        };
        int cu = u(rng) < 0.5 ? 0 : 1, cv = u(rng) < 0.5 ? 0 : 1;
        if (m % 2 == 1) {
            const RgbdObjectModel& big = models_.back();
            double fx = 0.55 + 0.25 * u(rng), fy = o.cylinder ? fx : 0.55 + 0.25 * u(rng), fz = 0.6 + 0.3 * u(rng);
            o.size_m = {big.size_m.x() * fx, big.size_m.y() * fy, big.size_m.z() * fz};
            if (o.cylinder) {
                o.faces = {crop(big.faces[0], fx, fz, cu, cv), crop(big.faces[1], fx, fx, cu, cv)};
            } else {
                double f[6][2] = {{fy, fz}, {fy, fz}, {fx, fz}, {fx, fz}, {fx, fy}, {fx, fy}};
                for (int k = 0; k < 6; ++k) o.faces.push_back(crop(big.faces[size_t(k)], f[k][0], f[k][1], cu, cv));
            }
            o.name = std::string(o.cylinder ? "cylinder " : "box ") + std::to_string(m) + " (small " + big.name + ")";
        } else if (o.cylinder) {
            double d = 0.07 + 0.04 * u(rng), h = 0.10 + 0.10 * u(rng);
            o.size_m = {d, d, h};
            o.name = "cylinder " + std::to_string(m);
            o.faces = {textures_->pickFrom(image, rng, M_PI * d / h, 0.6, 0.95), textures_->pickFrom(image, rng, 1.0, 0.3, 0.5)};
        } else {
            o.size_m = {0.08 + 0.07 * u(rng), 0.07 + 0.06 * u(rng), 0.05 + 0.13 * u(rng)};
            o.name = "box " + std::to_string(m);
            const auto& s = o.size_m;
            double aspects[6] = {s.y() / s.z(), s.y() / s.z(), s.x() / s.z(), s.x() / s.z(), s.x() / s.y(), s.x() / s.y()};
            for (double a : aspects) o.faces.push_back(textures_->pickFrom(image, rng, a, 0.4, 0.8));
        }
        models_.push_back(std::move(o));
    }
    // The mount: depth sensor above the table's near edge, looking at the scene centre; the
    // high-resolution camera beside it, looking at the same point.
    Eigen::Vector3d sensor(0, -params_.distance_m, params_.height_m), target(0, 0, 0);
    depth_ = PinholeCamera::lookAt(sensor, target, params_.depth_focal_px, params_.depth_focal_px,
                                   (params_.depth_width - 1) / 2.0, (params_.depth_height - 1) / 2.0,
                                   cv::Size(params_.depth_width, params_.depth_height));
    Eigen::Vector3d right = depth_.R_cw.transpose() * Eigen::Vector3d::UnitX();
    image_ = PinholeCamera::lookAt(sensor + params_.camera_offset_m * right, target, params_.camera_focal_px,
                                   params_.camera_focal_px, (params_.camera_width - 1) / 2.0,
                                   (params_.camera_height - 1) / 2.0, cv::Size(params_.camera_width, params_.camera_height));
}

std::vector<PlacedObject> RgbdSimulator::trainingScene(int model, unsigned seed) const {
    if (model < 0 || model >= int(models_.size())) throw Error("rgbd_sim: no object " + std::to_string(model));
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    return {{model, Eigen::Vector2d(0.04 * u(rng), 0.04 * u(rng)), 180.0 * u(rng)}};
}

std::vector<PlacedObject> RgbdSimulator::clutteredScene(int count, unsigned seed) const {
    std::mt19937 rng(seed);
    std::vector<int> order(models_.size());
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    std::uniform_real_distribution<double> ux(-0.22, 0.22), uy(-0.16, 0.20), yaw(-180, 180);
    std::vector<PlacedObject> out;
    auto radius = [&](int m) { return 0.5 * std::hypot(models_[size_t(m)].size_m.x(), models_[size_t(m)].size_m.y()); };
    for (int m : order) {
        if (int(out.size()) >= count) break;
        for (int attempt = 0; attempt < 300; ++attempt) {
            PlacedObject p{m, Eigen::Vector2d(ux(rng), uy(rng)), yaw(rng)};
            bool free = true;
            for (const auto& q : out)
                // Apart by more than the clustering distance (4 cm): occluding, not touching.
                if ((q.xy_m - p.xy_m).norm() < radius(m) + radius(q.model) + 0.05) free = false;
            if (free) {
                out.push_back(p);
                break;
            }
        }
    }
    return out;
}

void RgbdSimulator::addObject(std::vector<Facet>& facets, const PlacedObject& p, uint16_t base) const {
    const RgbdObjectModel& o = models_[size_t(p.model)];
    double yaw = p.yaw_deg * M_PI / 180.0;
    Eigen::Vector3d centre(p.xy_m.x(), p.xy_m.y(), o.size_m.z() / 2);
    if (o.cylinder) {
        addCylinder(facets, Eigen::Vector3d(p.xy_m.x(), p.xy_m.y(), 0), o.size_m.x() / 2, o.size_m.z(), 24, o.faces[0],
                    o.faces[1], base, uint16_t(base + 1));
        // The wrap's seam turns with the object.
        for (size_t i = facets.size() - 26; i < facets.size(); ++i) {
            Eigen::AngleAxisd r(yaw, Eigen::Vector3d::UnitZ());
            Eigen::Vector3d c(p.xy_m.x(), p.xy_m.y(), 0);
            facets[i].origin = c + r * (facets[i].origin - c);
            facets[i].u = r * facets[i].u;
            facets[i].v = r * facets[i].v;
        }
        return;
    }
    Eigen::Matrix3d axes = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    std::vector<uint16_t> surfaces;
    for (int f = 0; f < 6; ++f) surfaces.push_back(uint16_t(base + f));
    addBox(facets, centre, axes, o.size_m / 2, o.faces, surfaces);
}

RgbdFrame RgbdCapture::frame() const {
    RgbdFrame f;
    f.cloud = cloud;
    f.image = image;
    f.imageFromCloud = imageFromDepth;
    f.camera = {imageCamera.fx, imageCamera.fy, imageCamera.cx, imageCamera.cy, imageCamera.size};
    f.depthFocal_px = depthCamera.fx;
    return f;
}

RgbdCapture RgbdSimulator::capture(const std::vector<PlacedObject>& scene, unsigned seed) const {
    std::vector<Facet> facets;
    Facet table = makeQuad(Eigen::Vector3d(0, 0.05, 0), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(), 1.2, 0.9,
                           TextureSlot{tableMaterial_, cv::Rect2d(0, 0, textures_->level(tableMaterial_, 0).cols,
                                                                  textures_->level(tableMaterial_, 0).rows)},
                           kTableSurface);
    table.backdrop = true;
    addSubdividedQuad(facets, table, 6, 6);
    for (const auto& p : scene) addObject(facets, p, uint16_t(kObjectSurfaces + 10 * p.model));

    Renderer renderer(*textures_);
    Lighting light;
    cv::Vec3f bg(40, 40, 45);
    RenderOutput d, c;
    renderer.render(facets, depth_, light, bg, true, d);
    renderer.render(facets, image_, light, bg, true, c);
    std::mt19937 rng(seed);
    RgbdCapture out;
    out.depthCamera = depth_, out.imageCamera = image_;
    out.imageFromDepth = worldFromCamera(image_.R_cw, image_.t_cw).inverse() * worldFromCamera(depth_.R_cw, depth_.t_cw);

    cv::Mat noise(c.colour.size(), CV_32FC3);
    cv::RNG cvRng(seed * 2654435761u + 1);
    cvRng.fill(noise, cv::RNG::NORMAL, 0.0, params_.image_noise);
    cv::Mat img = c.colour + noise;
    img.convertTo(out.image, CV_8UC3);
    out.imageObject = cv::Mat(c.labels.size(), CV_16UC1);
    for (int y = 0; y < c.labels.rows; ++y)
        for (int x = 0; x < c.labels.cols; ++x) out.imageObject.at<uint16_t>(y, x) = objectOfSurface(c.labels.at<uint16_t>(y, x));

    const int W = depth_.size.width, H = depth_.size.height;
    Cloud& cloud = out.cloud;
    cloud.width = W, cloud.height = H;
    cloud.xyz.resize(size_t(W * H));
    cloud.rgb.resize(size_t(W * H));
    out.pointObject.assign(size_t(W * H), 0);
    std::uniform_real_distribution<double> u(0, 1);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            size_t i = size_t(y * W + x);
            float z = d.depth.at<float>(y, x);
            cv::Vec3f col = d.colour.at<cv::Vec3f>(y, x);
            cloud.rgb[i] = {uint8_t(std::clamp(col[2], 0.f, 255.f)), uint8_t(std::clamp(col[1], 0.f, 255.f)),
                            uint8_t(std::clamp(col[0], 0.f, 255.f))};
            out.pointObject[i] = objectOfSurface(d.labels.at<uint16_t>(y, x));
            bool hole = !std::isfinite(z);
            if (!hole && params_.depth_noise) {
                // Holes where the depth jumps (the projector's shadow and mixed pixels) and at random.
                float maxJump = 0;
                for (auto [dx, dy] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
                    int xx = std::clamp(x + dx, 0, W - 1), yy = std::clamp(y + dy, 0, H - 1);
                    float zz = d.depth.at<float>(yy, xx);
                    maxJump = std::max(maxJump, std::isfinite(zz) ? std::abs(zz - z) : 1.f);
                }
                if ((maxJump > 0.02f && u(rng) < 0.6) || u(rng) < params_.dropout) hole = true;
            }
            if (hole) {
                cloud.xyz[i] = Eigen::Vector3f(nan, nan, nan);
                out.pointObject[i] = 0;
                continue;
            }
            double zz = params_.depth_noise ? kinectDepth(z, depth_.fx, rng) : z;
            cloud.xyz[i] = Eigen::Vector3f(float((x - depth_.cx) * zz / depth_.fx), float((y - depth_.cy) * zz / depth_.fy),
                                           float(zz));
        }
    return out;
}

}  // namespace heft::hw::sim

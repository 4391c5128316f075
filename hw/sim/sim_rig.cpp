#include "hw/sim/sim_rig.h"

#include "core/error.h"
#include "hw/motions.h"
#include "hw/resources.h"

#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace heft::hw::sim {

void SimParams::bind(ParamSet& set, const std::string& prefix) {
    auto& params = *this;
    HEFT_SIM_PARAMS(HEFT_PARAM_BIND)
    set.addGroupRule(prefix, [this] { validate(); });
}

Eigen::Matrix3d graspRotation(const SimParams& p) {
    return (Eigen::AngleAxisd(p.grasp_yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(p.grasp_pitch_deg * M_PI / 180, Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
}

void SimParams::validate() const {
    const std::string prefix = "sim.";
    HEFT_SIM_PARAMS(HEFT_PARAM_CHECK)
    for (auto [name, deg] : {std::pair{"sim.grasp_yaw_deg", grasp_yaw_deg}, std::pair{"sim.grasp_pitch_deg", grasp_pitch_deg}}) {
        if (object != "cube" || std::abs(std::remainder(deg, 90.0)) <= 1e-9) continue;
        char value[32];
        std::snprintf(value, sizeof value, "%g", deg);
        throw Error(std::string(name) + ": " + value +
                    " deg would hold the cube by its edges: the fingers hold two faces (0, 90, 180 or -90)");
    }
    if (object == "can" && grasp_pitch_deg != 0)
        throw Error("sim.grasp_pitch_deg: a can is held upright (0), the fingers across its side");
    if (object == "board" && (grasp_pitch_deg != 0 || grasp_yaw_deg != 0))
        throw Error("sim.grasp_yaw_deg, sim.grasp_pitch_deg: the board is held facing the camera (both 0)");
    boardCorners();
}

std::pair<int, int> SimParams::boardCorners() const {
    int cols = 0, rows = 0;
    char end = 0;
    if (std::sscanf(board_corners.c_str(), "%dx%d%c", &cols, &rows, &end) != 2 || cols < 2 || rows < 2 || cols > 40 ||
        rows > 40)
        throw Error("sim.board_corners: '" + board_corners + "' is not COLSxROWS of inner corners (2 to 40 each), e.g. 9x6");
    return {cols, rows};
}

namespace {

const char* const kTableMaterial = "material:table";
const char* const kWallMaterial = "material:wall";
const char* const kFingerMaterial = "material:finger";
const char* const kBoardMaterial = "material:chessboard";
constexpr int kBoardTexels = 48;  // per square of the board's texture

// The board's texture: (cols + 1) x (rows + 1) squares inside a white margin of one square, so
// that its inner corners are cols x rows.
cv::Mat chessboardImage(int cols, int rows) {
    const int sq = kBoardTexels;
    cv::Mat img((rows + 3) * sq, (cols + 3) * sq, CV_8UC3, cv::Scalar(235, 235, 235));
    for (int j = 0; j <= rows; ++j)
        for (int i = 0; i <= cols; ++i)
            if ((i + j) % 2 == 0) img(cv::Rect((i + 1) * sq, (j + 1) * sq, sq, sq)).setTo(cv::Scalar(25, 25, 25));
    return img;
}

// Texture roles, fixed by the scene's texture seed: the arm, the gripper and the marker each get
// an image of their own. The other images are split in two: held objects (and the distractor)
// are printed with cells of the first half (a 4x4 grid of each image), the most textured cells
// first, as the paper's objects carry rich images; the background (clutter and wall posters)
// uses the second half. So no object shares its images with the background or with another
// object (the paper's assumption) while there are cells enough (66 for ten objects and the distractor).
constexpr int kCellGrid = 4;
constexpr int kObjectSlots = 10;  // object indices 0-9 have cells of their own; the distractor comes next

struct TextureRoles {
    int arm = 0, gripper = 0, marker = 0;
    std::vector<int> objectImages, backgroundImages;
    std::vector<TextureSlot> objectCells;      // richest first
    std::vector<TextureSlot> backgroundCells;
};

double richness(const cv::Mat& image, const cv::Rect& r) {
    cv::Mat grey, gx, gy;
    cv::Mat crop = image(r & cv::Rect(0, 0, image.cols, image.rows));
    if (crop.channels() == 3) cv::cvtColor(crop, grey, cv::COLOR_BGR2GRAY);
    else grey = crop;
    cv::Sobel(grey, gx, CV_32F, 1, 0);
    cv::Sobel(grey, gy, CV_32F, 0, 1);
    cv::Mat mag;
    cv::magnitude(gx, gy, mag);
    return cv::mean(mag)[0];
}

std::vector<TextureSlot> cellsOf(const TextureSet& set, const std::vector<int>& images, bool rankByRichness) {
    std::vector<std::pair<double, TextureSlot>> cells;
    for (int image : images) {
        const cv::Mat& img = set.level(image, 0);
        double w = img.cols / double(kCellGrid), h = img.rows / double(kCellGrid);
        for (int c = 0; c < kCellGrid * kCellGrid; ++c) {
            TextureSlot s;
            s.image = image;
            s.region = cv::Rect2d((c % kCellGrid) * w, (c / kCellGrid) * h, w, h);
            double score = rankByRichness ? richness(img, cv::Rect(s.region)) : 0.0;
            cells.emplace_back(score, s);
        }
    }
    std::stable_sort(cells.begin(), cells.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    std::vector<TextureSlot> out;
    for (auto& c : cells) out.push_back(c.second);
    return out;
}

TextureRoles assignRoles(const TextureSet& set, unsigned seed) {
    std::vector<int> perm(std::max(1, set.photoCount()));
    std::iota(perm.begin(), perm.end(), 0);
    std::mt19937 rng(seed);
    std::shuffle(perm.begin(), perm.end(), rng);
    TextureRoles r;
    int n = int(perm.size());
    r.arm = perm[0];
    r.gripper = perm[1 % n];
    r.marker = perm[2 % n];
    std::vector<int> pool(perm.begin() + std::min(3, n), perm.end());
    if (pool.size() < 2) pool = perm;
    size_t half = (pool.size() + 1) / 2;
    r.objectImages.assign(pool.begin(), pool.begin() + long(half));
    r.backgroundImages.assign(pool.begin() + long(std::min(half, pool.size() - 1)), pool.end());
    r.objectCells = cellsOf(set, r.objectImages, true);
    r.backgroundCells = cellsOf(set, r.backgroundImages, false);
    std::shuffle(r.backgroundCells.begin(), r.backgroundCells.end(), rng);
    return r;
}

// Face f of the object with this index (the distractor is index kObjectSlots). The cells are
// dealt round the eleven slots by richness, so every object and the distractor are about as
// richly textured as each other.
TextureSlot objectCell(const TextureRoles& roles, int index, int face) {
    return roles.objectCells[size_t(face * (kObjectSlots + 1) + index) % roles.objectCells.size()];
}

Eigen::Matrix3d yawAxes(double yaw_deg) {
    return Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

}  // namespace

SimRig::SimRig(SceneDescription scene, SimParams params, std::shared_ptr<const TextureSet> textures)
    : scene_(std::move(scene)), params_(std::move(params)), textures_(std::move(textures)), renderer_(*textures_) {
    params_.validate();
    cv::Size size(params_.width, params_.height);
    double cx = (size.width - 1) / 2.0, cy = (size.height - 1) / 2.0;
    left_ = PinholeCamera::lookAt(scene_.cameraPosition, scene_.cameraLookAt, params_.focal_px, params_.focal_px, cx,
                                  cy, size);
    right_ = left_;
    right_.t_cw = left_.t_cw - Eigen::Vector3d(params_.baseline_m, 0, 0);
    calib_ = StereoCalibration::rectified(size, params_.focal_px, params_.focal_px, cx, cy, params_.baseline_m);

    ArmLimits limits;
    limits.workspace_m = Eigen::AlignedBox3d(scene_.workspaceMin, scene_.workspaceMax);
    limits.maxSpeed_mps = scene_.maxSpeed_mps;
    Eigen::Vector3d home = defaultMotion().waypoints_m.front();
    arm_ = std::make_unique<SimArm>(limits, home, params_.gripper_lag_s, params_.gripper_noise_m,
                                    unsigned(params_.seed) * 7919u + 13u);
    buildStatic();
}

std::string SimRig::description() const {
    return "simulated rig (scene " + scene_.path + ", textures " + textures_->origin() + ", object " +
           params_.object + " #" + std::to_string(params_.object_index) + ")";
}

MotionCommand SimRig::defaultMotion() const {
    return teachingMotion(params_.motion, scene_.pathCentre, scene_.pathSide, params_.arm_speed_mps,
                          {params_.turn_step_deg, params_.tilt_deg});
}

unsigned SimRig::sessionSeed() const {
    // Sessions with different contents (an arm training run, each object's teaching run) see
    // different sensor noise and flicker even with one --seed, as two runs of a real camera do:
    // an arm database must not match the teaching run's arm by sharing its noise.
    uint32_t h = 2166136261u;
    auto mix = [&](uint32_t v) { h = (h ^ v) * 16777619u; };
    mix(uint32_t(params_.seed));
    for (char c : params_.object) mix(uint8_t(c));
    mix(uint32_t(params_.object_index));
    mix(params_.distractor ? 1u : 0u);
    mix(params_.marker ? 2u : 0u);
    return h;
}

uint16_t SimRig::addSurface(SurfaceClass cls, const std::string& name) {
    uint16_t id = uint16_t(surfaces_.size() + 1);
    surfaces_.push_back({id, cls, name});
    return id;
}

void SimRig::buildStatic() {
    const TextureSet& tex = *textures_;
    TextureRoles roles = assignRoles(tex, scene_.textureSeed);
    std::mt19937 rng(scene_.textureSeed);
    size_t backCell = 0;
    auto nextBackground = [&] { return roles.backgroundCells[backCell++ % roles.backgroundCells.size()]; };

    // Table top and its front edge.
    uint16_t table = addSurface(SurfaceClass::Table, "table");
    Eigen::Vector3d tc(scene_.tableCentre.x(), scene_.tableCentre.y(), 0);
    // The table top is a plain material (see loadTextures), not a photo: a photo of windows or
    // bricks on the table would make the floor of the scene one repeating pattern.
    TextureSlot tableTex;
    tableTex.image = std::max(0, tex.find(kTableMaterial));
    tableTex.region = cv::Rect2d(0, 0, tex.level(tableTex.image, 0).cols, tex.level(tableTex.image, 0).rows);
    Facet top = makeQuad(tc, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(), scene_.tableSize.x(),
                         scene_.tableSize.y(), tableTex, table);
    top.backdrop = true;
    addSubdividedQuad(static_, top, 8, 8);
    Eigen::Vector3d edge = tc + Eigen::Vector3d(0, -scene_.tableSize.y() / 2, -scene_.tableEdgeHeight / 2);
    static_.push_back(makeQuad(edge, -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), scene_.tableSize.x(),
                               scene_.tableEdgeHeight, nextBackground(), table));

    // The wall behind: a plain painted material with posters on it. Posters keep gaps between
    // them: two photos meeting edge to edge would draw long straight seams along image rows,
    // which no stereo matcher can place.
    uint16_t wall = addSurface(SurfaceClass::Background, "wall");
    double ww = scene_.wallX.y() - scene_.wallX.x(), wh = scene_.wallZ.y() - scene_.wallZ.x();
    TextureSlot wallTex;
    wallTex.image = std::max(0, tex.find(kWallMaterial));
    wallTex.region = cv::Rect2d(0, 0, tex.level(wallTex.image, 0).cols, tex.level(wallTex.image, 0).rows);
    Facet wallFacet = makeQuad(Eigen::Vector3d(scene_.wallX.x() + ww / 2, scene_.wallY, scene_.wallZ.x() + wh / 2),
                               -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), ww, wh, wallTex, wall);
    wallFacet.backdrop = true;
    addSubdividedQuad(static_, wallFacet, 4, 3);
    double tw = ww / scene_.wallTilesX, th = wh / scene_.wallTilesZ;
    // Posters fill scene.wall.poster_fill of their tile, placed at random within it.
    double fill = std::clamp(scene_.posterFill, 0.1, 1.0);
    std::uniform_real_distribution<double> jitter(-(1 - fill) / 2, (1 - fill) / 2);
    for (int i = 0; i < scene_.wallTilesX; ++i)
        for (int j = 0; j < scene_.wallTilesZ; ++j) {
            uint16_t id = addSurface(SurfaceClass::Background, "wall poster " + std::to_string(i) + "," + std::to_string(j));
            Eigen::Vector3d c(scene_.wallX.x() + (i + 0.5 + jitter(rng)) * tw, scene_.wallY - 0.002,
                              scene_.wallZ.x() + (j + 0.5 + jitter(rng)) * th);
            double pw = tw * fill, ph = th * fill;
            static_.push_back(makeQuad(c, -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), pw, ph,
                                       tex.pickFrom(roles.backgroundImages[size_t(i * scene_.wallTilesZ + j) %
                                                                           roles.backgroundImages.size()],
                                                    rng, pw / ph, 0.6, 1.0),
                                       id));
        }

    // Clutter on the table.
    int k = 0;
    for (const auto& b : scene_.background) {
        std::string name = "background " + std::to_string(k++);
        if (b.type == BackgroundItem::Type::Box) {
            uint16_t id = addSurface(SurfaceClass::Background, name + " (box)");
            std::vector<TextureSlot> faces;
            for (int f = 0; f < 6; ++f) faces.push_back(nextBackground());
            addBox(static_, Eigen::Vector3d(b.centre.x(), b.centre.y(), b.size.z() / 2), yawAxes(b.yaw_deg),
                   b.size / 2, faces, {id});
        } else {
            uint16_t id = addSurface(SurfaceClass::Background, name + " (cylinder)");
            addCylinder(static_, Eigen::Vector3d(b.centre.x(), b.centre.y(), 0), b.radius, b.height, 32,
                        nextBackground(), nextBackground(), id, id);
        }
    }

    // The arm's own textures (one image for the links, one for the gripper, one for the marker).
    const char* linkNames[4] = {"arm base", "arm upper link", "arm forearm", "arm wrist"};
    // Each long face gets a crop with the face's own aspect ratio, so the texture is not
    // stretched into streaks that repeat along the image rows.
    const double linkLength[4] = {scene_.shoulderHeight, scene_.upperLength, scene_.foreLength, scene_.wristLength};
    const double linkWidth[4] = {scene_.linkWidth * 1.3, scene_.linkWidth, scene_.linkWidth * 0.85, scene_.linkWidth * 0.6};
    for (int i = 0; i < 4; ++i) {
        linkSurf_[i] = addSurface(SurfaceClass::Arm, linkNames[i]);
        std::vector<TextureSlot> faces;
        for (int f = 0; f < 4; ++f) faces.push_back(tex.pickFrom(roles.arm, rng, linkWidth[i] / linkLength[i], 0.5, 0.95));
        for (int f = 4; f < 6; ++f) faces.push_back(tex.pickFrom(roles.arm, rng, 1.0, 0.1, 0.2));
        linkTex_.push_back(faces);
    }
    palmSurf_ = addSurface(SurfaceClass::Gripper, "gripper palm");
    fingerSurf_ = addSurface(SurfaceClass::Gripper, "gripper fingers");
    for (int f = 0; f < 6; ++f) palmTex_.push_back(tex.pickFrom(roles.gripper, rng, 2.5, 0.3, 0.6));
    for (int f = 0; f < 6; ++f) {
        if (scene_.fingersTextured) {
            fingerTex_.push_back(tex.pickFrom(roles.gripper, rng, 0.4, 0.2, 0.5));
            continue;
        }
        TextureSlot metal;
        metal.image = std::max(0, tex.find(kFingerMaterial));
        metal.region = cv::Rect2d(0, 0, tex.level(metal.image, 0).cols, tex.level(metal.image, 0).rows);
        fingerTex_.push_back(metal);
    }
    markerSurf_ = addSurface(SurfaceClass::Marker, "gripper marker");
    markerTex_ = tex.pickFrom(roles.marker, rng, scene_.markerSize.x() / scene_.markerSize.y(), 0.5, 0.8);

    // Held object: six cells (cube faces; a can uses the first two for side and caps).
    if (params_.object == "board") {
        boardSurf_ = addSurface(SurfaceClass::HeldObject, "held calibration board");
        boardTex_.image = tex.find(kBoardMaterial);
        if (boardTex_.image < 0) throw Error("the texture set has no calibration board (sim.object board needs loadTextures)");
        boardTex_.region = cv::Rect2d(0, 0, tex.level(boardTex_.image, 0).cols, tex.level(boardTex_.image, 0).rows);
        boardBackTex_.image = std::max(0, tex.find(kFingerMaterial));
        boardBackTex_.region = cv::Rect2d(0, 0, tex.level(boardBackTex_.image, 0).cols, tex.level(boardBackTex_.image, 0).rows);
    } else if (params_.object != "none") {
        const char* faceNames[6] = {"+x", "-x", "+y", "-y", "top", "bottom"};
        for (int f = 0; f < 6; ++f) {
            objectTex_.push_back(objectCell(roles, params_.object_index, f));
            objectSurf_.push_back(addSurface(SurfaceClass::HeldObject,
                                             "held " + params_.object + " " + std::to_string(params_.object_index) +
                                                 (params_.object == "cube" ? std::string(" face ") + faceNames[f]
                                                                           : std::string(f ? " cap" : " side"))));
        }
    }
    if (params_.distractor) {
        distractorSurf_ = addSurface(SurfaceClass::Distractor, "distractor");
        // Object cells of its own, after those of the ten objects of an experiment.
        for (int f = 0; f < 6; ++f) distractorTex_.push_back(objectCell(roles, kObjectSlots, f));
    }
}

void SimRig::addLink(std::vector<Facet>& out, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double width,
                     int link) const {
    Eigen::Vector3d dir = b - a;
    double len = dir.norm();
    if (len < 1e-6) return;
    dir /= len;
    Eigen::Vector3d side = dir.cross(Eigen::Vector3d::UnitZ());
    if (side.norm() < 1e-6) side = Eigen::Vector3d::UnitX();
    side.normalize();
    Eigen::Matrix3d axes;
    axes.col(0) = side;
    axes.col(1) = dir.cross(side);  // completes a right-handed frame with dir as z
    axes.col(2) = dir;
    addBox(out, (a + b) / 2, axes, Eigen::Vector3d(width / 2, width / 2, len / 2), linkTex_[link], {linkSurf_[link]});
}

void SimRig::buildDynamic(double t, std::vector<Facet>& out) const {
    // The arm's position is the commanded gripper reference, the centre of a cube held between
    // the fingers: the arm takes the same pose whatever it holds (as a real arm following a
    // path would), and a can hangs lower, its top where a cube's would be.
    const Eigen::Vector3d ref = arm_->truePosition();
    // The gripper, the marker and the held object are built upright about `ref` and then turned
    // with the wrist (the arm's chain ends at the turned palm).
    const size_t heldFrom = out.size();
    bool can = params_.object == "can";
    double hx = can ? scene_.canRadius : scene_.cubeSize / 2;
    double hz = can ? scene_.canHeight / 2 : scene_.cubeSize / 2;
    const Eigen::Vector3d g = ref - Eigen::Vector3d(0, 0, hz - scene_.cubeSize / 2);  // the held object's centre
    const auto& P = scene_.palm;
    // Held by the finger tips: the object's top is scene.gripper.object_gap below the palm.
    Eigen::Vector3d palm = ref + Eigen::Vector3d(0, 0, scene_.cubeSize / 2 + scene_.objectGap + P.z() / 2);
    if (armShown_) {
        addBox(out, palm, Eigen::Matrix3d::Identity(), P / 2, palmTex_, {palmSurf_});
        double fingerX = hx + scene_.fingerThickness / 2 + 0.001;
        double palmBottom = palm.z() - P.z() / 2;
        for (double s : {-1.0, 1.0}) {
            Eigen::Vector3d c(g.x() + s * fingerX, g.y(), palmBottom - scene_.fingerLength / 2);
            addBox(out, c, Eigen::Matrix3d::Identity(),
                   Eigen::Vector3d(scene_.fingerThickness, scene_.fingerDepth, scene_.fingerLength) / 2, fingerTex_,
                   {fingerSurf_});
        }
    }
    if (params_.marker && armShown_) {
        // A card taped to the palm's camera side, its lower edge at the palm's: taller than the
        // palm, it stands up in front of the wrist.
        Eigen::Vector3d c = palm + Eigen::Vector3d(0, -P.y() / 2 - 0.001, -P.z() / 2 + scene_.markerSize.y() / 2);
        out.push_back(makeQuad(c, -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), scene_.markerSize.x(),
                               scene_.markerSize.y(), markerTex_, markerSurf_));
    }
    if (params_.object == "board") {
        // The plate facing the camera (-y), in front of the fingers; its back a plain material.
        auto [centre, width, height] = boardPlate(g);
        out.push_back(makeQuad(centre, -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), width, height, boardTex_, boardSurf_));
        out.push_back(makeQuad(centre + Eigen::Vector3d(0, 0.002, 0), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), width,
                               height, boardBackTex_, boardSurf_));
    }
    if (!objectTex_.empty()) {
        const size_t objectFrom = out.size();
        addHeldObject(out, g, can, hz);
        if (params_.grasp_yaw_deg != 0 || params_.grasp_pitch_deg != 0)
            turnFacets(out, objectFrom, graspRotation(params_), g);
    }
    const Eigen::Matrix3d R = arm_->trueOrientation().toRotationMatrix();
    const bool turned = !R.isIdentity(0.0);
    if (turned) turnFacets(out, heldFrom, R, ref);
    if (armShown_) addArm(out, palm, ref, R, turned);
    if (params_.distractor) {
        double w = params_.distractor_speed_mps / scene_.distractorRadius;
        Eigen::Vector3d c = scene_.distractorCentre +
                            scene_.distractorRadius * Eigen::Vector3d(std::cos(w * t), 0, std::sin(w * t));
        addObjectShape(out, c, can, hz, distractorTex_, {distractorSurf_});
    }
}

// The arm: base pillar, then a two-link chain solved in the vertical plane through the shoulder
// and the wrist (elbow up), then the wrist down to the palm.
void SimRig::addArm(std::vector<Facet>& out, const Eigen::Vector3d& palm, const Eigen::Vector3d& ref,
                    const Eigen::Matrix3d& R, bool turned) const {
    const auto& P = scene_.palm;
    Eigen::Vector3d base = scene_.armBase;
    Eigen::Vector3d shoulder = base + Eigen::Vector3d(0, 0, scene_.shoulderHeight);
    Eigen::Vector3d palmTop = palm + Eigen::Vector3d(0, 0, P.z() / 2);
    Eigen::Vector3d wrist = palmTop + Eigen::Vector3d(0, 0, scene_.wristLength);
    if (turned) {
        palmTop = ref + R * (palmTop - ref);
        wrist = palmTop + R * Eigen::Vector3d(0, 0, scene_.wristLength);
    }
    Eigen::Vector3d sw = wrist - shoulder;
    double d = std::clamp(sw.norm(), 1e-6, scene_.upperLength + scene_.foreLength - 1e-6);
    Eigen::Vector3d dir = sw.normalized();
    double a = (scene_.upperLength * scene_.upperLength - scene_.foreLength * scene_.foreLength + d * d) / (2 * d);
    double h = std::sqrt(std::max(0.0, scene_.upperLength * scene_.upperLength - a * a));
    Eigen::Vector3d up = Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ().dot(dir) * dir;
    if (up.norm() < 1e-6) up = Eigen::Vector3d::UnitX();
    Eigen::Vector3d elbow = shoulder + a * dir + h * up.normalized();
    // Widths as in buildStatic(), which sized the textures.
    addLink(out, base, shoulder, scene_.linkWidth * 1.3, 0);
    addLink(out, shoulder, elbow, scene_.linkWidth, 1);
    addLink(out, elbow, wrist, scene_.linkWidth * 0.85, 2);
    addLink(out, wrist, palmTop, scene_.linkWidth * 0.6, 3);
}

SimRig::BoardPlate SimRig::boardPlate(const Eigen::Vector3d& heldCentre) const {
    auto [cols, rows] = params_.boardCorners();
    const double sq = params_.board_square_m;
    return {heldCentre + Eigen::Vector3d(0, -kBoardAhead_m, -kBoardDrop_m), (cols + 3) * sq, (rows + 3) * sq};
}

Eigen::Isometry3d SimRig::gripperFromBoard() const {
    // The board's frame as OpenCV's calibration takes it: the origin at the first inner corner
    // (the texture's top left, two squares in), x along the rows, y down the columns, z into the
    // board; the gripper's frame is the arm's reported pose (the held object's reference point).
    auto [centre, width, height] = boardPlate(Eigen::Vector3d::Zero());
    const double sq = params_.board_square_m;
    Eigen::Isometry3d g = Eigen::Isometry3d::Identity();
    Eigen::Matrix3d R;
    R.col(0) = Eigen::Vector3d::UnitX();
    R.col(1) = -Eigen::Vector3d::UnitZ();
    R.col(2) = Eigen::Vector3d::UnitY();
    g.linear() = R;
    g.translation() = centre + Eigen::Vector3d(-width / 2 + 2 * sq, 0, height / 2 - 2 * sq);
    return g;
}

Eigen::Isometry3d SimRig::baseFromCamera() const { return heft::worldFromCamera(left_.R_cw, left_.t_cw); }

void SimRig::addHeldObject(std::vector<Facet>& out, const Eigen::Vector3d& centre, bool can, double hz) const {
    addObjectShape(out, centre, can, hz, objectTex_, objectSurf_);
}

void SimRig::addObjectShape(std::vector<Facet>& out, const Eigen::Vector3d& c, bool can, double hz,
                            const std::vector<TextureSlot>& tex, const std::vector<uint16_t>& surf) const {
    if (can) {
        addCylinder(out, c - Eigen::Vector3d(0, 0, hz), scene_.canRadius, scene_.canHeight, 32, tex[0], tex[1], surf[0],
                    surf[std::min<size_t>(1, surf.size() - 1)]);
    } else {
        addBox(out, c, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Constant(scene_.cubeSize / 2), tex, surf);
    }
}

double SimRig::gainAt(double t, std::mt19937& rng) const {
    std::normal_distribution<double> n(0.0, 1.0);
    return 1.0 + params_.illumination_variation * std::sin(2 * M_PI * t / params_.illumination_period_s) +
           params_.illumination_flicker * n(rng);
}

cv::Mat SimRig::finish(const cv::Mat& colour, std::mt19937& rng) const {
    cv::Mat img = colour;
    if (params_.blur_sigma > 0) cv::GaussianBlur(colour, img, cv::Size(0, 0), params_.blur_sigma);
    if (params_.noise_sigma > 0) {
        cv::Mat noise(img.size(), CV_32FC3);
        cv::RNG cvRng(uint64_t(rng()) << 32 | rng());
        cvRng.fill(noise, cv::RNG::NORMAL, 0.0, params_.noise_sigma);
        img = img + noise;
    }
    cv::Mat out;
    img.convertTo(out, CV_8UC3);
    return out;
}

void SimRig::renderAt(double t, cv::Mat& left, cv::Mat& right, GroundTruth* truth) {
    std::vector<Facet> facets = static_;
    buildDynamic(t, facets);
    // One generator per frame, seeded by (seed, time), so any frame renders the same in any order.
    std::mt19937 rng(sessionSeed() * 1000003u + unsigned(std::lround(t * 1000.0)));
    Lighting light;
    light.gain = gainAt(t, rng);
    cv::Vec3f bg(float(scene_.backgroundColour.x()), float(scene_.backgroundColour.y()),
                 float(scene_.backgroundColour.z()));
    RenderOutput l, r;
    if (leftRasters_.size() != static_.size()) leftRasters_.assign(static_.size(), {}), rightRasters_.assign(static_.size(), {});
    renderer_.render(facets, left_, light, bg, truth != nullptr, l, &leftRasters_);
    Lighting rightLight = light;
    rightLight.gain *= 0.985;  // the two cameras' exposures never agree exactly
    renderer_.render(facets, right_, rightLight, bg, false, r, &rightRasters_);
    left = finish(l.colour, rng);
    right = finish(r.colour, rng);
    if (truth) {
        cv::Mat depth = l.depth.clone();
        depth.setTo(0, depth == std::numeric_limits<float>::infinity());
        *truth = GroundTruth(l.labels, depth);
    }
}

std::vector<std::vector<uint16_t>> SimRig::addClutter(const std::vector<ClutterObject>& objects) {
    TextureRoles roles = assignRoles(*textures_, scene_.textureSeed);
    const char* faceNames[6] = {"+x", "-x", "+y", "-y", "top", "bottom"};
    std::vector<std::vector<uint16_t>> ids;
    for (size_t n = 0; n < objects.size(); ++n) {
        const ClutterObject& c = objects[n];
        std::vector<TextureSlot> tex;
        std::vector<uint16_t> surf;
        for (int f = 0; f < 6; ++f) {
            // Unknown objects take background cells, dealt from the end so posters rarely share them.
            size_t nb = roles.backgroundCells.size();
            tex.push_back(c.objectIndex >= 0 ? objectCell(roles, c.objectIndex, f)
                                             : roles.backgroundCells[nb - 1 - (n * 6 + size_t(f) + surfaces_.size()) % nb]);
            surf.push_back(addSurface(SurfaceClass::Distractor,
                                      "clutter cube " + std::to_string(c.objectIndex) + " face " + faceNames[f]));
        }
        Eigen::Matrix3d axes = yawAxes(c.yaw_deg);
        if (c.pitch_deg != 0) axes = Eigen::AngleAxisd(c.pitch_deg * M_PI / 180.0, Eigen::Vector3d::UnitX()) * axes;
        addBox(static_, c.centre_m, axes, Eigen::Vector3d::Constant(scene_.cubeSize / 2), tex, surf);
        ids.push_back(std::move(surf));
    }
    return ids;
}

void SimRig::setPlacedObjects(const std::vector<ClutterObject>& objects) {
    if (!placedFrom_) placedFrom_ = std::pair{static_.size(), surfaces_.size()};
    static_.resize(placedFrom_->first);
    surfaces_.resize(placedFrom_->second);
    leftRasters_.clear(), rightRasters_.clear();  // the static scene changed
    addClutter(objects);
}

StereoFrame SimRig::frameAt(double t) {
    StereoFrame f;
    f.index = int64_t(std::lround(t * params_.frame_rate_hz));
    f.time_s = t;
    arm_->advanceTo(t);
    renderAt(t, f.left, f.right, &truth_);
    f.arm = arm_->state();
    return f;
}

std::optional<StereoFrame> SimRig::next() {
    if (params_.fail_after_frames > 0 && index_ >= params_.fail_after_frames)
        throw Error("simulated camera stopped delivering frames after frame " + std::to_string(index_ - 1) +
                    " (sim.fail_after_frames)");
    StereoFrame f;
    f.index = index_;
    f.time_s = double(index_) / params_.frame_rate_hz;
    arm_->advanceTo(f.time_s);
    renderAt(f.time_s, f.left, f.right, &truth_);
    f.arm = arm_->state();
    ++index_;
    return f;
}

std::shared_ptr<const TextureSet> loadTextures(const SimParams& params, const SceneDescription& scene) {
    auto set = std::make_shared<TextureSet>(params.textures.empty() ? TextureSet::procedural(24, 20111207u)
                                                                     : TextureSet::fromFolder(params.textures));
    set->addMaterial(kTableMaterial, cv::Scalar(scene.tableColour.x(), scene.tableColour.y(), scene.tableColour.z()),
                     scene.tableContrast, scene.textureSeed);
    set->addMaterial(kWallMaterial, cv::Scalar(190, 200, 205), 0.6, scene.textureSeed + 1);
    set->addMaterial(kFingerMaterial, cv::Scalar(150, 150, 155), 0.15, scene.textureSeed + 2);
    if (params.object == "board") {
        auto [cols, rows] = params.boardCorners();
        set->addMaterialImage(kBoardMaterial, chessboardImage(cols, rows));
    }
    return set;
}

SceneDescription loadScene(const SimParams& params) {
    SceneDescription s = SceneDescription::load(params.scene.empty() ? resourcePath("scenes/default.yml") : params.scene);
    params.validate();  // the registry's limits, also for parameters set in code
    if (params.path_side_m > 0) s.pathSide = params.path_side_m;
    return s;
}

std::unique_ptr<SimRig> makeSimRig(const SimParams& params, std::shared_ptr<const TextureSet> textures) {
    SceneDescription description = loadScene(params);
    if (!textures) textures = loadTextures(params, description);
    return std::make_unique<SimRig>(std::move(description), params, std::move(textures));
}

}  // namespace heft::hw::sim

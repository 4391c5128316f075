// heft_scale_library: a library of N unique reference images cut from the shared photographs, and
// photos of known references with their outlines, for the scale benchmark of issue 44
// (tests/bench/scale_benchmark.sh).
//
// References are tiles of the shared photographs that never overlap (sourcesIn): each is cut into
// bands, each band into square tiles of one side (96, 128, 160 or 192 px in turn: distinct
// scales of the paintings' content), tiles with few SIFT features left out. Past the tiles there
// are, the tiles mirrored left to right follow, the last tile's first (SIFT is not
// mirror-invariant: a mirrored tile is another reference; the photographed ones, the first, keep
// no mirrored twin). Each photo shows one reference warped by a random perspective, turned, lit
// differently, with noise and JPEG artefacts, on a background cut from the grocery shop photos
// (in no library), and its truth is the reference's outline there.
//
//   heft_scale_library --out DIR --refs N [--photos M] [--seed S]
// writes DIR/models/NAME.jpg, DIR/queries/qNNNN.jpg and DIR/truth.json (recognize-eval's format).
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Tile {
    int source;
    cv::Rect rect;
    bool mirrored = false;
};

std::vector<fs::path> imagesIn(const fs::path& dir) {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().extension() == ".jpg") out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

// A tile with too little structure for SIFT (a plain sky, a blank reference) is no reference:
// it needs kMinFeatures of them (learn-image refuses fewer than 4; a photo of it needs more).
bool textured(const cv::Mat& grey) {
    constexpr int kMinFeatures = 20;
    static const cv::Ptr<cv::SIFT> sift = cv::SIFT::create();
    std::vector<cv::KeyPoint> keypoints;
    sift->detect(grey, keypoints);
    return int(keypoints.size()) >= kMinFeatures;
}

// `inside`: the part of the image that may be cut (a painting's outline in a photo); empty: all of it.
std::vector<Tile> tilesOf(int source, const cv::Mat& grey, const std::vector<cv::Point2f>& inside) {
    static const int kSides[] = {96, 128, 160, 192};
    auto within = [&](const cv::Rect& r) {
        if (inside.empty()) return true;
        for (cv::Point2f c : {cv::Point2f(float(r.x), float(r.y)), cv::Point2f(float(r.br().x), float(r.y)),
                              cv::Point2f(float(r.br().x), float(r.br().y)), cv::Point2f(float(r.x), float(r.br().y))})
            if (cv::pointPolygonTest(inside, c, false) < 0) return false;
        return true;
    };
    std::vector<Tile> out;
    int band = 0;
    for (int y = 0; y < grey.rows; ++band) {
        const int side = kSides[(source + band) % 4];
        if (y + side > grey.rows) break;
        for (int x = 0; x + side <= grey.cols; x += side) {
            const cv::Rect r(x, y, side, side);
            if (within(r) && textured(grey(r))) out.push_back({source, r});
        }
        y += side;
    }
    return out;
}

// What references are cut from: the museum's reference paintings whole, then the paintings in its
// photos that are not among the references (each within its outline), the texture photographs
// and one image of the Middlebury stereo pair. No two show the same thing.
struct Source {
    fs::path image;
    std::vector<cv::Point2f> inside;
};

std::vector<Source> sourcesIn(const fs::path& shared) {
    std::vector<Source> out;
    for (const auto& p : imagesIn(shared / "recognition/museum/models")) out.push_back({p, {}});
    std::ifstream truthFile(shared / "recognition/museum/truth.json");
    const auto truth = nlohmann::json::parse(truthFile, nullptr, false);
    if (truth.is_object() && truth.contains("queries"))
        for (const auto& [photo, paintings] : truth["queries"].items())
            for (const auto& p : paintings) {
                if (!p["model"].is_null()) continue;
                std::vector<cv::Point2f> outline;
                for (const auto& c : p["corners"]) outline.emplace_back(c[0].get<float>(), c[1].get<float>());
                out.push_back({shared / "recognition/museum/queries" / (photo + ".jpg"), outline});
            }
    for (const auto& p : imagesIn(shared / "textures")) out.push_back({p, {}});
    out.push_back({shared / "stereo/middlebury-motorcycle/im0.png", {}});
    return out;
}

cv::Mat referenceImage(const std::vector<cv::Mat>& sources, const Tile& t) {
    cv::Mat tile = sources[size_t(t.source)](t.rect).clone();
    if (t.mirrored) cv::flip(tile, tile, 1);
    return tile;
}

// The reference seen by a phone: a random perspective and turn, 40-75% of a 480 x 480 photo,
// another light, noise, a JPEG. Its outline in the photo is returned.
std::vector<cv::Point2f> photograph(const cv::Mat& reference, const cv::Mat& background, std::mt19937& rng, cv::Mat& photo) {
    std::uniform_real_distribution<double> u(0, 1);
    const cv::Size size(480, 480);
    cv::resize(background, photo, size, 0, 0, cv::INTER_AREA);
    const double side = (0.40 + 0.35 * u(rng)) * size.width, angle = (u(rng) - 0.5) * 50 * CV_PI / 180;
    const cv::Point2f centre(float(size.width * (0.35 + 0.3 * u(rng))), float(size.height * (0.35 + 0.3 * u(rng))));
    std::vector<cv::Point2f> corners;
    const double jitter = 0.12 * side;
    for (int k = 0; k < 4; ++k) {
        const double a = angle + CV_PI / 4 + k * CV_PI / 2 + CV_PI;  // top-left first, clockwise
        const double r = side / std::sqrt(2.0);
        corners.emplace_back(float(centre.x + r * std::cos(a) + jitter * (u(rng) - 0.5)),
                             float(centre.y + r * std::sin(a) + jitter * (u(rng) - 0.5)));
    }
    const float w = float(reference.cols), h = float(reference.rows);
    const std::vector<cv::Point2f> own = {{0, 0}, {w, 0}, {w, h}, {0, h}};
    const cv::Mat H = cv::getPerspectiveTransform(own, corners);
    cv::Mat lit;
    reference.convertTo(lit, -1, 0.75 + 0.5 * u(rng), (u(rng) - 0.5) * 40);
    cv::Mat warped, mask;
    cv::warpPerspective(lit, warped, H, size, cv::INTER_LINEAR);
    cv::warpPerspective(cv::Mat(reference.size(), CV_8U, cv::Scalar(255)), mask, H, size, cv::INTER_NEAREST);
    warped.copyTo(photo, mask);
    cv::Mat noise(photo.size(), photo.type());
    cv::randn(noise, cv::Scalar::all(0), cv::Scalar::all(3));
    cv::add(photo, noise, photo, cv::noArray(), photo.type());
    std::vector<unsigned char> jpeg;
    cv::imencode(".jpg", photo, jpeg, {cv::IMWRITE_JPEG_QUALITY, 80});
    photo = cv::imdecode(jpeg, cv::IMREAD_COLOR);
    return corners;
}

int usage(const char* why) {
    std::fprintf(stderr, "heft_scale_library: %s\nusage: heft_scale_library --out DIR --refs N [--photos M] [--seed S]\n", why);
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    fs::path out;
    long refs = 0, photos = 100;
    unsigned seed = 44;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string o = argv[i];
        if (o == "--out") out = argv[i + 1];
        else if (o == "--refs") refs = std::atol(argv[i + 1]);
        else if (o == "--photos") photos = std::atol(argv[i + 1]);
        else if (o == "--seed") seed = unsigned(std::atol(argv[i + 1]));
        else return usage(("unknown option " + o).c_str());
    }
    if (out.empty() || refs <= 0 || photos < 0) return usage("--out and a positive --refs are needed");
    const fs::path shared = HEFT_SHARED_DATA;
    const auto cutFrom = sourcesIn(shared);
    const auto backgrounds = imagesIn(shared / "recognition/grocery/queries");
    if (cutFrom.size() < 2 || backgrounds.empty()) return usage("the shared museum and grocery photographs are not there");

    std::vector<cv::Mat> sources;
    std::vector<std::string> sourceNames;
    std::vector<Tile> tiles;
    for (const auto& [path, inside] : cutFrom) {
        cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
        if (image.empty()) continue;
        cv::Mat grey;
        cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
        const auto own = tilesOf(int(sources.size()), grey, inside);
        tiles.insert(tiles.end(), own.begin(), own.end());
        sources.push_back(image);
        sourceNames.push_back(path.parent_path().filename().string() + "-" + path.stem().string());
    }
    std::mt19937 rng(seed);
    std::shuffle(tiles.begin(), tiles.end(), rng);
    // Mirror images from the last tile back: the photographed references (the first ones) keep
    // no mirrored twin in the library, whose symmetric features would be their look-alikes.
    const size_t unique = tiles.size();
    for (size_t i = unique; i-- > 0 && tiles.size() < size_t(refs);) tiles.push_back({tiles[i].source, tiles[i].rect, true});
    if (tiles.size() < size_t(refs))
        return usage(("the shared photographs give " + std::to_string(tiles.size()) + " references, fewer than --refs").c_str());
    tiles.resize(size_t(refs));

    fs::create_directories(out / "models");
    fs::create_directories(out / "queries");
    std::vector<std::string> names;
    for (size_t i = 0; i < tiles.size(); ++i) {
        const Tile& t = tiles[i];
        char name[96];
        std::snprintf(name, sizeof name, "%s_%d_%d_%d%s", sourceNames[size_t(t.source)].c_str(), t.rect.x, t.rect.y,
                      t.rect.width, t.mirrored ? "_m" : "");
        names.push_back(name);
        cv::imwrite((out / "models" / (names.back() + ".jpg")).string(), referenceImage(sources, t), {cv::IMWRITE_JPEG_QUALITY, 92});
    }
    // Photos of references spread evenly over the library (the first `photos` of a smaller
    // library with the same seed are the same references: libraries of 100, 1,000 and 10,000
    // share their photos when made with --photos at most 100).
    nlohmann::json queries = nlohmann::json::object();
    std::uniform_int_distribution<size_t> pickBackground(0, backgrounds.size() - 1);
    for (long q = 0; q < std::min<long>(photos, refs); ++q) {
        const size_t ref = size_t(q);
        cv::Mat background = cv::imread(backgrounds[pickBackground(rng)].string(), cv::IMREAD_COLOR), photo;
        const auto corners = photograph(referenceImage(sources, tiles[ref]), background, rng, photo);
        char name[32];
        std::snprintf(name, sizeof name, "q%04d", int(q));
        cv::imwrite((out / "queries" / (std::string(name) + ".jpg")).string(), photo);
        nlohmann::json outline = nlohmann::json::array();
        for (const auto& c : corners) outline.push_back({c.x, c.y});
        queries[name] = nlohmann::json::array({{{"model", names[ref]}, {"corners", outline}}});
    }
    std::ofstream(out / "truth.json") << nlohmann::json{{"about", "heft_scale_library: each photo shows one reference, "
                                                                  "warped onto a grocery shop photo; corners its outline"},
                                                         {"queries", queries}}
                                             .dump(1)
                                      << "\n";
    std::printf("%zu references (%zu unique tiles of %zu photographs; %zu mirrored), %ld photos -> %s\n", tiles.size(),
                std::min(unique, tiles.size()), sources.size(), tiles.size() > unique ? tiles.size() - unique : size_t(0),
                std::min<long>(photos, refs), out.c_str());
    return 0;
}

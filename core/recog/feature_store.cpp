#include "core/recog/feature_store.h"

#include "core/io/checksum.h"
#include "core/io/mapped_file.h"
#include "core/recog/index_file.h"
#include "core/teach/descriptor.h"

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>

namespace heft {

namespace {

// The file: magic, the header's offset and length (two little-endian uint64), the sections (each
// at a multiple of 64 bytes), then the header (JSON: counts, names, poses, and per section its
// offset, length and checksum).
constexpr char kMagic[8] = {'H', 'E', 'F', 'T', 'F', 'S', '0', '1'};
constexpr size_t kPreamble = 24, kAlign = 64;
constexpr const char* kFormat = "heft-feature-store/1";

struct Section {
    std::string name;
    const void* data;
    size_t bytes;
};

// The per-row values: read where a search touches them, so not checksummed on every open (a
// changed byte there changes a distance or a position, not a control path); `heft db check`
// verifies them. The object of each row is checked on every open: it indexes arrays.
bool perRowValues(const std::string& name) {
    return name == "descriptors" || name == "snapshot_of" || name == "point_of" || name == "keypoints" ||
           name == "sizes_px" || name == "positions_m" || name == "image_size" || name == "sizes_m";
}

// A descriptor matrix as stored: bytes (SIFT's own, as the recognizer keeps them) or float32,
// continuous; any other type as float32.
cv::Mat storable(const cv::Mat& m) {
    if (m.empty()) return cv::Mat(0, kSiftDescriptorSize, CV_8U);
    if (m.type() != CV_8U && m.type() != CV_32F) {
        cv::Mat f;
        m.convertTo(f, CV_32F);
        return f;
    }
    return m.isContinuous() ? m : m.clone();
}

const char* typeName(const cv::Mat& m) { return m.type() == CV_8U ? "u8" : "f32"; }

std::string hex(uint64_t v) {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(v));
    return text;
}

bool writeAll(std::FILE* f, const void* data, size_t bytes) { return bytes == 0 || std::fwrite(data, 1, bytes, f) == bytes; }

bool writeFile(const std::string& path, const std::vector<Section>& sections, nlohmann::json header) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return false;
    bool ok = writeAll(f, kMagic, sizeof kMagic) && writeAll(f, std::string(kPreamble - sizeof kMagic, '\0').data(), kPreamble - sizeof kMagic);
    size_t at = kPreamble;
    const std::string zeros(kAlign, '\0');
    for (const Section& s : sections) {
        const size_t pad = (kAlign - at % kAlign) % kAlign;
        ok = ok && writeAll(f, zeros.data(), pad);
        at += pad;
        header["sections"][s.name] = {{"offset", at}, {"bytes", s.bytes}, {"checksum", hex(Checksum::of(s.data, s.bytes))},
                                      {"checked_on_open", !perRowValues(s.name)}};
        ok = ok && writeAll(f, s.data, s.bytes);
        at += s.bytes;
    }
    const std::string text = header.dump();
    ok = ok && writeAll(f, text.data(), text.size());
    const uint64_t place[2] = {uint64_t(at), uint64_t(text.size())};
    ok = ok && std::fseek(f, long(sizeof kMagic), SEEK_SET) == 0 && writeAll(f, place, sizeof place);
    ok = ok && std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
    ok = (std::fclose(f) == 0) && ok;
    return ok;
}

// `rows` values of a section in place (the section checked to hold them, 64-byte aligned).
template <class T>
Column<T> viewOf(const unsigned char* p, size_t rows) {
    return Column<T>::view(reinterpret_cast<const T*>(p), rows);
}

template <class T>
std::vector<T> copyOf(const unsigned char* p, size_t bytes) {
    std::vector<T> out(bytes / sizeof(T));
    if (bytes) std::memcpy(static_cast<void*>(out.data()), p, bytes);
    return out;
}

}  // namespace

std::string featureStorePath(const std::string& databasePath) {
    return indexFileBeside(databasePath, 0).beside(".features");
}

bool writeFeatureStore(const std::string& path, const std::string& key, const db::ObjectFeatureSet& s,
                       const Column<float>& sizes_m, const LearnedLayouts& l) {
    const size_t rows = size_t(s.descriptors.rows);
    if (s.objectOf.size() != rows || s.snapshotOf.size() != rows || s.pointOf.size() != rows ||
        s.keypoints.size() != rows || s.sizes_px.size() != rows || s.positions_m.size() != rows ||
        s.imageSizeOf.size() != rows || sizes_m.size() != rows)
        return false;  // not a prepared set: nothing to keep
    const cv::Mat descriptors = storable(s.descriptors), negatives = storable(s.negatives);
    const cv::Mat layouts = l.layouts.empty() ? cv::Mat(0, kLayoutSide * kLayoutSide, CV_32F) : l.layouts.clone();
    const size_t L = size_t(layouts.rows);
    if (l.object.size() != L || l.view.size() != L || l.aspect.size() != L) return false;
    std::vector<Section> sections = {
        {"descriptors", descriptors.data, descriptors.total() * descriptors.elemSize()},
        {"negatives", negatives.data, negatives.total() * negatives.elemSize()},
        {"object_of", s.objectOf.data(), rows * sizeof(int)},
        {"snapshot_of", s.snapshotOf.data(), rows * sizeof(int64_t)},
        {"point_of", s.pointOf.data(), rows * sizeof(int64_t)},
        {"keypoints", s.keypoints.data(), rows * sizeof(cv::Point2f)},
        {"sizes_px", s.sizes_px.data(), rows * sizeof(float)},
        {"positions_m", s.positions_m.data(), rows * sizeof(Eigen::Vector3f)},
        {"image_size", s.imageSizeOf.data(), rows * sizeof(cv::Size)},
        {"sizes_m", sizes_m.data(), rows * sizeof(float)},
        {"layouts", layouts.data, layouts.total() * layouts.elemSize()},
        {"layout_object", l.object.data(), L * sizeof(int)},
        {"layout_view", l.view.data(), L * sizeof(int64_t)},
        {"layout_aspect", l.aspect.data(), L * sizeof(double)},
        {"unrelated", l.unrelatedDistances.data(), l.unrelatedDistances.size() * sizeof(float)},
    };
    nlohmann::json poses = nlohmann::json::array();
    for (const auto& [view, pose] : s.cameraFromGripperOf) {
        const Eigen::Matrix4d m = pose.matrix();
        poses.push_back({{"view", view}, {"matrix", std::vector<double>(m.data(), m.data() + 16)}});
    }
    nlohmann::json header = {{"format", kFormat},
                             {"key", key},
                             {"rows", rows},
                             {"negative_rows", negatives.rows},
                             {"layout_rows", L},
                             {"unrelated", l.unrelatedDistances.size()},
                             {"descriptor_type", typeName(descriptors)},
                             {"negative_type", typeName(negatives)},
                             {"object_names", s.objectNames},
                             {"camera_from_gripper", poses},
                             {"sections", nlohmann::json::object()}};
    const std::string temporary = path + ".tmp-" + std::to_string(::getpid());
    std::error_code ec;
    if (!writeFile(temporary, sections, header)) {
        std::filesystem::remove(temporary, ec);
        return false;
    }
    std::filesystem::rename(temporary, path, ec);
    if (ec) std::filesystem::remove(temporary, ec);
    return !ec;
}

namespace {

// The header of a mapped store, or why it is none.
std::string readHeader(const MappedFile& file, nlohmann::json& header, size_t& headerAt) {
    if (file.size() < kPreamble || std::memcmp(file.data(), kMagic, sizeof kMagic) != 0) return "not a Heft feature store";
    uint64_t place[2];
    std::memcpy(place, file.data() + sizeof kMagic, sizeof place);
    if (place[0] < kPreamble || place[0] > file.size() || place[1] > file.size() - place[0] || place[1] == 0)
        return "its header lies outside the file (cut short?)";
    if (place[0] + place[1] != file.size()) return "it has bytes after its header";
    header = nlohmann::json::parse(file.data() + place[0], file.data() + place[0] + place[1], nullptr, false);
    if (header.is_discarded() || !header.is_object()) return "its header is not JSON";
    if (header.value("format", "") != kFormat) return "not a " + std::string(kFormat) + " file";
    headerAt = size_t(place[0]);
    return {};
}

}  // namespace

namespace {

bool openStore(const std::string& path, const std::string* key, bool everyByte, PreparedFeatures& out,
               std::string* problem) {
    auto fail = [&](std::string w) {
        if (problem) *problem = std::move(w);
        return false;
    };
    auto file = MappedFile::open(path);
    if (!file) return fail("absent");
    nlohmann::json h;
    size_t headerAt = 0;
    if (std::string bad = readHeader(*file, h, headerAt); !bad.empty()) return fail(bad);
    try {
        if (key && h.at("key").get<std::string>() != *key) return fail("stale");
        const size_t rows = h.at("rows").get<size_t>(), negRows = h.at("negative_rows").get<size_t>();
        const size_t L = h.at("layout_rows").get<size_t>(), U = h.at("unrelated").get<size_t>();
        const std::string type = h.at("descriptor_type").get<std::string>(), negType = h.at("negative_type").get<std::string>();
        for (const std::string& t : {type, negType})
            if (t != "u8" && t != "f32") return fail("its descriptors are of an unknown type");
        const size_t d = type == "u8" ? 1 : sizeof(float), dn = negType == "u8" ? 1 : sizeof(float);
        // Counts beyond what the file holds are refused before any size is multiplied out.
        if (rows > file->size() || negRows > file->size() || L > file->size() || U > file->size())
            return fail("its counts exceed the file");
        const std::vector<std::pair<std::string, size_t>> expected = {
            {"descriptors", rows * kSiftDescriptorSize * d}, {"negatives", negRows * kSiftDescriptorSize * dn},
            {"object_of", rows * sizeof(int)}, {"snapshot_of", rows * sizeof(int64_t)}, {"point_of", rows * sizeof(int64_t)},
            {"keypoints", rows * sizeof(cv::Point2f)}, {"sizes_px", rows * sizeof(float)},
            {"positions_m", rows * sizeof(Eigen::Vector3f)}, {"image_size", rows * sizeof(cv::Size)},
            {"sizes_m", rows * sizeof(float)}, {"layouts", L * kLayoutSide * kLayoutSide * sizeof(float)},
            {"layout_object", L * sizeof(int)}, {"layout_view", L * sizeof(int64_t)}, {"layout_aspect", L * sizeof(double)},
            {"unrelated", U * sizeof(float)}};
        std::map<std::string, const unsigned char*> at;
        for (const auto& [name, bytes] : expected) {
            const auto& s = h.at("sections").at(name);
            const size_t offset = s.at("offset").get<size_t>(), length = s.at("bytes").get<size_t>();
            if (length != bytes) return fail("its " + name + " section has " + std::to_string(length) + " bytes, not " + std::to_string(bytes));
            if (offset % kAlign != 0 || offset < kPreamble || offset > headerAt || length > headerAt - offset)
                return fail("its " + name + " section lies outside the file (cut short?)");
            // Only the sections written as checked on open may be skipped then: an altered header
            // cannot exempt the others.
            const bool skip = !everyByte && perRowValues(name) && !s.at("checked_on_open").get<bool>();
            if (!skip && s.at("checksum").get<std::string>() != hex(Checksum::of(file->data() + offset, length)))
                return fail("its " + name + " section was altered");
            at[name] = file->data() + offset;
        }
        PreparedFeatures p;
        db::ObjectFeatureSet& set = p.set;
        set.objectNames = h.at("object_names").get<std::vector<std::string>>();
        auto cvType = [](const std::string& t) { return t == "u8" ? CV_8U : CV_32F; };
        set.descriptors = cv::Mat(int(rows), kSiftDescriptorSize, cvType(type), const_cast<unsigned char*>(at["descriptors"]));
        set.negatives = cv::Mat(int(negRows), kSiftDescriptorSize, cvType(negType), const_cast<unsigned char*>(at["negatives"]));
        // The per-row columns view the mapping: nothing copied, pages read where touched.
        set.objectOf = viewOf<int>(at["object_of"], rows);
        set.snapshotOf = viewOf<int64_t>(at["snapshot_of"], rows);
        set.pointOf = viewOf<int64_t>(at["point_of"], rows);
        set.keypoints = viewOf<cv::Point2f>(at["keypoints"], rows);
        set.sizes_px = viewOf<float>(at["sizes_px"], rows);
        set.positions_m = viewOf<Eigen::Vector3f>(at["positions_m"], rows);
        set.imageSizeOf = viewOf<cv::Size>(at["image_size"], rows);
        p.sizes_m = viewOf<float>(at["sizes_m"], rows);
        const int objects = int(set.objectNames.size());
        for (int o : set.objectOf)
            if (o < 0 || o >= objects) return fail("a feature names object " + std::to_string(o) + " of " + std::to_string(objects));
        LearnedLayouts& l = p.layouts;
        // The layouts view the mapping too (a learned view's is 1 KB: 10 MB for 10,000 views).
        l.layouts = L ? cv::Mat(int(L), kLayoutSide * kLayoutSide, CV_32F, const_cast<unsigned char*>(at["layouts"]))
                      : cv::Mat(0, kLayoutSide * kLayoutSide, CV_32F);
        l.object = copyOf<int>(at["layout_object"], L * sizeof(int));
        l.view = copyOf<int64_t>(at["layout_view"], L * sizeof(int64_t));
        l.aspect = copyOf<double>(at["layout_aspect"], L * sizeof(double));
        l.unrelatedDistances = copyOf<float>(at["unrelated"], U * sizeof(float));
        for (int o : l.object)
            if (o < 0 || o >= objects) return fail("a layout names object " + std::to_string(o) + " of " + std::to_string(objects));
        for (const auto& pose : h.at("camera_from_gripper")) {
            const auto m = pose.at("matrix").get<std::vector<double>>();
            if (m.size() != 16) return fail("a gripper pose is not a 4 x 4 matrix");
            Eigen::Isometry3d T;
            T.matrix() = Eigen::Map<const Eigen::Matrix4d>(m.data());
            set.cameraFromGripperOf.emplace(pose.at("view").get<int64_t>(), T);
        }
        p.mapping = std::move(file);
        out = std::move(p);
        return true;
    } catch (const nlohmann::json::exception& e) {
        return fail(std::string("its header is incomplete (") + e.what() + ")");
    }
}

}  // namespace

bool openFeatureStore(const std::string& path, const std::string& key, PreparedFeatures& out, std::string* problem) {
    return openStore(path, &key, false, out, problem);
}

std::string featureStoreProblem(const std::string& path) {
    PreparedFeatures ignored;
    std::string problem;
    return openStore(path, nullptr, true, ignored, &problem) ? std::string() : problem;
}

}  // namespace heft

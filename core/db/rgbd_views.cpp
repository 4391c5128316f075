// The object database's RGB-D views (paper 2): one row per learned view, its descriptors as
// float32 blobs.
#include "core/db/object_database.h"

#include "core/db/object_database_statements.h"
#include "core/error.h"

#include <opencv2/imgcodecs.hpp>

namespace heft::db {

namespace {
void checkRgbdView(const RgbdViewRecord& v) {
    if (v.object.empty()) throw Error("an RGB-D view needs its object's name");
    if (v.orientation != "radial" && v.orientation != "local")
        throw Error("RGB-D view of '" + v.object + "': orientation must be radial or local");
    if (v.gray.empty() || v.gray.type() != CV_32F || v.gray.cols != 128)
        throw Error("RGB-D view of '" + v.object + "': no Gray-SIFT descriptors (an untextured object?)");
    if (v.color.type() != CV_32F || v.color.cols != 32 || v.color.rows != v.gray.rows)
        throw Error("RGB-D view of '" + v.object + "': CyColor descriptors do not match the keypoints");
}
}  // namespace

void ObjectDatabase::insertRgbdView(const RgbdViewRecord& v) {
    checkRgbdView(v);
    cv::Mat g = v.gray.isContinuous() ? v.gray : v.gray.clone(), c = v.color.isContinuous() ? v.color : v.color.clone();
    auto q = st_->insertRgbdView.use();
    q.bind(1, ensureObject(v.object, "", nowIso8601())).bind(2, v.created.empty() ? nowIso8601() : v.created);
    q.bind(3, v.source).bind(4, v.orientation).bind(5, int64_t(g.rows));
    q.bindBlob(6, g.data, g.total() * g.elemSize()).bindBlob(7, c.data, c.total() * c.elemSize());
    q.bind(8, v.x_m).bind(9, v.y_m).bind(10, v.z_m);
    std::vector<uint8_t> jpeg;
    if (!v.image.empty() && cv::imencode(".jpg", v.image, jpeg, {cv::IMWRITE_JPEG_QUALITY, 90}))
        q.bindBlob(11, jpeg.data(), jpeg.size());
    else
        q.bindNull(11);
    q.run();
}

int64_t ObjectDatabase::addRgbdView(const RgbdViewRecord& v) {
    Transaction t(*this);
    insertRgbdView(v);
    int64_t id = db_->lastInsertId();
    t.commit();
    return id;
}

std::vector<RgbdViewRecord> ObjectDatabase::rgbdViews(bool withImages) const {
    std::vector<RgbdViewRecord> out;
    auto q = st_->rgbdViews.use();
    const int cId = q.column("id"), cObject = q.column("object"), cCreated = q.column("created");
    const int cSource = q.column("source"), cOrientation = q.column("orientation"), cKeypoints = q.column("keypoints");
    const int cGray = q.column("gray"), cColor = q.column("color"), cX = q.column("x_m"), cY = q.column("y_m");
    const int cZ = q.column("z_m"), cJpeg = q.column("jpeg");
    while (q.step()) {
        RgbdViewRecord v;
        v.id = q.integer(cId), v.object = q.text(cObject), v.created = q.text(cCreated), v.source = q.text(cSource);
        v.orientation = q.text(cOrientation);
        int n = int(q.integer(cKeypoints));
        size_t grayBytes = 0, colorBytes = 0, bytes = 0;
        const void* g = q.blob(cGray, &grayBytes);
        const void* c = q.blob(cColor, &colorBytes);
        if (n <= 0 || grayBytes != size_t(n) * 128 * 4 || colorBytes != size_t(n) * 32 * 4) {
            throw Error(path_ + ": RGB-D view " + std::to_string(v.id) + " claims " + std::to_string(n) +
                        " keypoints but its descriptor blobs hold " + std::to_string(grayBytes) + " and " +
                        std::to_string(colorBytes) + " bytes (run heft db check)");
        }
        v.gray = cv::Mat(n, 128, CV_32F, const_cast<void*>(g)).clone();
        v.color = cv::Mat(n, 32, CV_32F, const_cast<void*>(c)).clone();
        v.x_m = q.real(cX), v.y_m = q.real(cY), v.z_m = q.real(cZ);
        if (withImages) {
            const void* j = q.blob(cJpeg, &bytes);
            if (j && bytes > 0) v.image = cv::imdecode(cv::Mat(1, bytes, CV_8U, const_cast<void*>(j)), cv::IMREAD_COLOR);
        }
        out.push_back(std::move(v));
    }
    return out;
}

}  // namespace heft::db

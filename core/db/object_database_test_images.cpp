// Test images with their ground-truth labels, and experiment results: the evaluation's rows.
#include "core/db/object_database.h"
#include "core/db/object_database_statements.h"
#include "core/db/row_codec.h"
#include "core/db/statement.h"
#include "core/error.h"

#include <opencv2/imgcodecs.hpp>

namespace heft::db {

using namespace rows;

int64_t ObjectDatabase::addTestImage(const TestImage& image) {
    if (image.left.empty()) throw Error("test image '" + image.name + "' has no pixels");
    if (!image.right.empty() && image.right.size() != image.left.size())
        throw Error("test image '" + image.name + "': left and right differ in size");
    if (!image.labels.empty() && (image.labels.size() != image.left.size() || image.labels.type() != CV_8U))
        throw Error("test image '" + image.name + "': the label mask is " + std::to_string(image.labels.cols) + "x" +
                    std::to_string(image.labels.rows) + ", the image " + std::to_string(image.left.cols) + "x" +
                    std::to_string(image.left.rows));
    auto q = st_->testImageByName.use();
    q.bind(1, image.name);
    bool exists = q.step();
    q.reset();
    if (exists) throw Error(path_ + " already holds a test image named '" + image.name + "'");
    Transaction t(*this);
    int64_t id = insertTestImage(image, image.name);
    t.commit();
    return id;
}

int64_t ObjectDatabase::insertTestImage(const TestImage& image, const std::string& name) {
    const std::string what = "test image '" + image.name + "': its ";
    std::vector<uint8_t> l = png(image.left, what + "left image");
    std::vector<uint8_t> r = image.right.empty() ? std::vector<uint8_t>() : png(image.right, what + "right image");
    auto s = st_->insertTestImage.use();
    s.bind(1, name).bind(2, image.source).bindBlob(3, l.data(), l.size());
    if (r.empty()) s.bindNull(4);
    else s.bindBlob(4, r.data(), r.size());
    s.bind(5, image.calibration).bind(6, int64_t(image.left.cols)).bind(7, int64_t(image.left.rows))
        .bind(8, nowIso8601()).run();
    int64_t id = db_->lastInsertId();
    if (!image.labels.empty()) {
        std::vector<uint8_t> m = png(image.labels, what + "label mask");
        st_->setLabels.bind(1, id).bindBlob(2, m.data(), m.size()).bind(3, classesJson(image.classes))
            .bind(4, image.labelledBy).bind(5, nowIso8601()).run();
    }
    return id;
}

void ObjectDatabase::setLabels(int64_t imageId, const cv::Mat& labels, const std::map<int, LabelClass>& classes,
                               const std::string& labelledBy) {
    setLabels({{imageId, labels, classes, labelledBy}});
}

void ObjectDatabase::setLabels(const std::vector<LabelWrite>& writes) {
    std::vector<std::vector<uint8_t>> pngs;
    for (const auto& w : writes) {
        if (w.labels.type() != CV_8U) throw Error("a label mask is one 8-bit channel");
        Statement size(db_.get(), "SELECT name, width, height FROM test_images WHERE id = ?");
        size.bind(1, w.imageId);
        if (!size.step()) throw Error(path_ + ": no test image " + std::to_string(w.imageId) + " (nothing was changed)");
        if (w.labels.cols != size.integer(1) || w.labels.rows != size.integer(2))
            throw Error("the label mask for test image '" + size.text(0) + "' is " + std::to_string(w.labels.cols) + "x" +
                        std::to_string(w.labels.rows) + ", the image " + std::to_string(size.integer(1)) + "x" +
                        std::to_string(size.integer(2)) + " (nothing was changed)");
        pngs.push_back(png(w.labels, "the label mask for test image '" + size.text(0) + "'"));
    }
    Transaction t(*this);
    for (size_t i = 0; i < writes.size(); ++i)
        st_->setLabels.bind(1, writes[i].imageId).bindBlob(2, pngs[i].data(), pngs[i].size())
            .bind(3, classesJson(writes[i].classes)).bind(4, writes[i].labelledBy).bind(5, nowIso8601()).run();
    t.commit();
}

std::vector<TestImage> ObjectDatabase::testImages(bool withPixels) const {
    std::vector<TestImage> out;
    auto s = (withPixels ? st_->testImages : st_->testImageNames).use();
    const int cId = s.column("id"), cName = s.column("name"), cSource = s.column("source");
    const int cCalibration = s.column("calibration"), cLeft = s.column("left_png"), cRight = s.column("right_png");
    const int cMask = s.column("mask_png"), cClasses = s.column("classes"), cLabelledBy = s.column("labelled_by");
    while (s.step()) {
        TestImage t;
        t.id = s.integer(cId), t.name = s.text(cName), t.source = s.text(cSource), t.calibration = s.text(cCalibration);
        size_t bytes = 0;
        if (withPixels) {
            const void* b = s.blob(cLeft, &bytes);
            t.left = unpng(b, bytes, cv::IMREAD_COLOR);
            b = s.blob(cRight, &bytes);
            t.right = unpng(b, bytes, cv::IMREAD_COLOR);
            b = s.blob(cMask, &bytes);
            t.labels = unpng(b, bytes, cv::IMREAD_GRAYSCALE);
            if (t.left.empty()) {
                throw Error(path_ + ": test image '" + t.name + "' cannot be decoded");
            }
        }
        t.classes = classesFromJson(s.text(cClasses));
        t.labelledBy = s.text(cLabelledBy);
        out.push_back(std::move(t));
    }
    return out;
}

int64_t ObjectDatabase::addExperiment(const std::string& name, const std::string& parametersJson,
                                      const std::string& resultJson) {
    Transaction t(*this);
    st_->insertExperiment.bind(1, name).bind(2, nowIso8601()).bind(3, parametersJson).bind(4, resultJson).run();
    int64_t id = db_->lastInsertId();
    t.commit();
    return id;
}

std::vector<ExperimentRecord> ObjectDatabase::experiments() const {
    std::vector<ExperimentRecord> out;
    auto s = st_->experiments.use();
    const int cId = s.column("id"), cName = s.column("name"), cCreated = s.column("created");
    const int cParameters = s.column("parameters"), cResult = s.column("result");
    while (s.step()) out.push_back({s.integer(cId), s.text(cName), s.text(cCreated), s.text(cParameters), s.text(cResult)});
    return out;
}

std::string ObjectDatabase::freeTestImageName(const std::string& base) const {
    std::string name = base;
    for (int k = 2;; ++k) {
        auto q = st_->testImageByName.use();
        q.bind(1, name);
        if (!q.step()) return name;
        q.reset();
        name = base + " #" + std::to_string(k);
    }
}

}  // namespace heft::db

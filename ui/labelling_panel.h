#pragma once
// Labelling mode: the test images of a test-set database, each with its SIFT features, labelled
// by region (polygon, brush, grab-cut from the operator's strokes) and by feature (click);
// classes background, arm and each object. Undo/redo, shortcuts for every frequent action,
// progress through the set (unlabelled images marked); Save writes the image's mask and classes
// into the database; Export/Import as PNG masks plus JSON.
#include "ui/label_canvas.h"

#include <QString>
#include <QStringList>
#include <QWidget>

#include <functional>
#include <map>
#include <string>
#include <vector>

class QVBoxLayout;
class QComboBox;
class QLabel;
class QLineEdit;
class QListWidget;
class QSpinBox;
class QUndoStack;

namespace heft::db { struct LabelClass; }

namespace heft::ui {

class LabellingPanel : public QWidget {
    Q_OBJECT
public:
    explicit LabellingPanel(QWidget* parent = nullptr);
    ~LabellingPanel() override;
    // Opens (or creates) a test-set database; false (and message()) when it cannot.
    bool openTestSet(const QString& path);
    // Adds image files as test images (unlabelled); false, naming the file, for one that does not
    // load (the others are added).
    bool addImages(const QStringList& files);
    // Adds a frame of the live source (a stereo pair with its rectified calibration JSON).
    bool addFrame(const cv::Mat& left, const cv::Mat& right, const std::string& calibrationJson, const std::string& name);
    // Objects the class list offers besides those the images' labels name already.
    void setKnownObjects(const QStringList& names);
    bool selectImage(int row);
    int imageCount() const;
    int currentImage() const;
    void setCurrentClass(const QString& kind, const QString& object = {});
    bool save();
    bool exportLabels(const QString& dir);
    bool importLabels(const QString& dir);
    void grabCut();
    // The paper's manual baseline: `count` snapshots of a taught object of `source` become test
    // images to label; then their labelled features go into a manual database `out`.
    bool addSnapshotsOf(const QString& source, const QString& object, int count = 6);
    bool buildManualDatabase(const QString& source, const QString& out);
    void setTeachingDatabase(const QString& path) { teachingDatabase_ = path; }
    LabelCanvas* canvas() const { return canvas_; }
    QUndoStack* undoStack() const { return undo_; }
    QListWidget* imageList() const { return list_; }
    const QString& message() const { return message_; }
    const QString& testSetPath() const { return path_; }

signals:
    void messageChanged(QString message);

private:
    void buildFileRows(QVBoxLayout* layout);
    void buildManualRow(QVBoxLayout* layout);
    void buildToolbars(QVBoxLayout* layout);
    void buildClassRow(QVBoxLayout* layout);
    void buildImageArea(QVBoxLayout* layout);
    void say(const QString& m);
    // Runs work and says its message, or says why it failed; false then.
    bool attempt(const std::function<QString()>& work);
    void refreshList();
    void refreshClasses();
    QString path_, message_, teachingDatabase_;
    struct Image;
    std::vector<Image> images_;
    std::map<int, std::pair<std::string, std::string>> classes_;  // value -> kind, object (the current image's)
    QStringList known_;
    QLineEdit* pathEdit_;
    QListWidget* list_;
    QComboBox* classBox_;
    QSpinBox* brush_;
    QLabel* progress_;
    LabelCanvas* canvas_;
    QUndoStack* undo_;
};

}  // namespace heft::ui

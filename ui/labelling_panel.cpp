#include "ui/labelling_panel.h"
#include "ui/user_paths.h"

#include "core/label/grab_cut.h"
#include "core/io/image_file.h"

#include "core/db/object_database.h"
#include "core/error.h"
#include "core/label/label_files.h"
#include "core/label/manual_database.h"
#include "core/sift_features.h"
#include "ui/counted.h"
#include "ui/image_convert.h"

#include <QAction>
#include <QActionGroup>
#include <QComboBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QSpinBox>
#include <QToolBar>
#include <QUndoCommand>
#include <QUndoStack>
#include <QVBoxLayout>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace heft::ui {

struct LabellingPanel::Image {
    db::TestImage image;
    QImage shown;
    std::vector<cv::Point2f> features;  // SIFT keypoints of the left image (computed when first opened)
    bool featuresReady = false;
    bool dirty = false;
};

namespace {

// One edit of the mask: redo shows `after`, undo `before` (the canvas did it already on push).
class MaskEdit : public QUndoCommand {
public:
    MaskEdit(LabelCanvas* canvas, cv::Mat before, cv::Mat after)
        : QUndoCommand(QObject::tr("label edit")), canvas_(canvas), before_(std::move(before)), after_(std::move(after)) {}
    void undo() override { canvas_->setMask(before_); }
    void redo() override {
        if (first_) first_ = false;
        else canvas_->setMask(after_);
    }

private:
    LabelCanvas* canvas_;
    cv::Mat before_, after_;
    bool first_ = true;
};

}  // namespace

LabellingPanel::LabellingPanel(QWidget* parent) : QWidget(parent) {
    auto* layout = new QVBoxLayout(this);
    buildFileRows(layout);
    buildManualRow(layout);
    buildToolbars(layout);
    buildClassRow(layout);
    buildImageArea(layout);
}

// The test set: its file, and images and labels in and out.
void LabellingPanel::buildFileRows(QVBoxLayout* layout) {
    auto* fileRow = new QHBoxLayout;
    pathEdit_ = new QLineEdit(this);
    pathEdit_->setPlaceholderText(tr("test-set database (.heftdb)"));
    auto* open = new QPushButton(tr("Open"), this);
    auto* add = new QPushButton(tr("Add images..."), this);
    auto* exp = new QPushButton(tr("Export..."), this);
    auto* imp = new QPushButton(tr("Import..."), this);
    // Two rows, so the panel fits a narrow dock: the test set, then what to do with it.
    fileRow->addWidget(pathEdit_, 1);
    fileRow->addWidget(open);
    layout->addLayout(fileRow);
    auto* fileActions = new QHBoxLayout;
    for (auto* b : {add, exp, imp}) fileActions->addWidget(b);
    fileActions->addStretch(1);
    layout->addLayout(fileActions);
    connect(open, &QPushButton::clicked, this, [this] { openTestSet(pathEdit_->text()); });
    connect(pathEdit_, &QLineEdit::returnPressed, this, [this] { openTestSet(pathEdit_->text()); });
    connect(add, &QPushButton::clicked, this, [this] {
        addImages(QFileDialog::getOpenFileNames(this, tr("Test images"), folderBeside(path_.isEmpty() ? teachingDatabase_ : path_),
                                                tr("Images (*.png *.jpg *.jpeg *.bmp *.tif)")));
    });
    connect(exp, &QPushButton::clicked, this, [this] {
        QString d = QFileDialog::getExistingDirectory(this, tr("Export labels to"), folderBeside(path_));
        if (!d.isEmpty()) exportLabels(d);
    });
    connect(imp, &QPushButton::clicked, this, [this] {
        QString d = QFileDialog::getExistingDirectory(this, tr("Import labels from"), folderBeside(path_));
        if (!d.isEmpty()) importLabels(d);
    });
}

// The paper's manual baseline: snapshots to segment, and the database built from them.
void LabellingPanel::buildManualRow(QVBoxLayout* layout) {
    auto* manualRow = new QHBoxLayout;
    auto* snaps = new QPushButton(tr("Snapshots of an object..."), this);
    snaps->setToolTip(tr("Six snapshots of a taught object of the teaching database become images to segment by hand"));
    auto* build = new QPushButton(tr("Build manual database..."), this);
    build->setToolTip(tr("The labelled snapshots' features, labelled by your masks, into a manual database (the paper's baseline)"));
    manualRow->addWidget(snaps);
    manualRow->addWidget(build);
    manualRow->addStretch(1);
    layout->addLayout(manualRow);
    connect(snaps, &QPushButton::clicked, this, [this] {
        QString object = QInputDialog::getItem(this, tr("Snapshots to segment"),
                                               tr("Segment six snapshots of this object by hand:"), known_, 0, false);
        if (!object.isEmpty()) addSnapshotsOf(teachingDatabase_, object);
    });
    connect(build, &QPushButton::clicked, this, [this] {
        QString out = QFileDialog::getSaveFileName(this, tr("Manual database"), pathBeside(teachingDatabase_, "manual.heftdb"),
                                                   tr("Heft databases (*.heftdb)"));
        if (!out.isEmpty()) buildManualDatabase(teachingDatabase_, out);
    });
}

// Drawing, editing and moving between images: short toolbars, one a row.
void LabellingPanel::buildToolbars(QVBoxLayout* layout) {
    auto* tools = new QToolBar(this);
    auto* group = new QActionGroup(this);
    auto tool = [&](const QString& name, const QKeySequence& key, LabelCanvas::Tool t) {
        QAction* a = tools->addAction(name);
        a->setCheckable(true);
        a->setShortcut(key);
        a->setShortcutContext(Qt::WidgetWithChildrenShortcut);
        a->setToolTip(tr("%1 (%2)").arg(name, key.toString()));
        group->addAction(a);
        connect(a, &QAction::triggered, this, [this, t] { canvas_->setTool(t); });
        addAction(a);
        return a;
    };
    tool(tr("Polygon"), QKeySequence(Qt::Key_P), LabelCanvas::Tool::Polygon)->setChecked(true);
    tool(tr("Brush"), QKeySequence(Qt::Key_B), LabelCanvas::Tool::Brush);
    tool(tr("Feature"), QKeySequence(Qt::Key_F), LabelCanvas::Tool::Feature);
    // Short toolbars, one a row, rather than one that overflows a narrow dock: drawing, editing, images.
    auto* steps = new QToolBar(this);
    auto* images = new QToolBar(this);
    auto action = [&](QToolBar* bar, const QString& name, const QKeySequence& key, auto slot) {
        QAction* a = bar->addAction(name);
        a->setShortcut(key);
        a->setShortcutContext(Qt::WidgetWithChildrenShortcut);
        a->setToolTip(tr("%1 (%2)").arg(name, key.toString()));
        connect(a, &QAction::triggered, this, slot);
        addAction(a);
        return a;
    };
    tools->addSeparator();
    action(tools, tr("Grab-cut"), QKeySequence(Qt::Key_G), [this] { grabCut(); });
    undo_ = new QUndoStack(this);
    action(steps, tr("Undo"), QKeySequence::Undo, [this] { undo_->undo(); });
    action(steps, tr("Redo"), QKeySequence::Redo, [this] { undo_->redo(); });
    action(steps, tr("Save"), QKeySequence::Save, [this] { save(); });
    action(images, tr("Previous"), QKeySequence(Qt::Key_PageUp), [this] { selectImage(currentImage() - 1); });
    action(images, tr("Next"), QKeySequence(Qt::Key_PageDown), [this] { selectImage(currentImage() + 1); });
    action(images, tr("Next unlabelled"), QKeySequence(Qt::Key_N), [this] {
        for (int i = 1; i <= imageCount(); ++i) {
            int k = (currentImage() + i) % std::max(1, imageCount());
            if (images_[size_t(k)].image.labels.empty()) return void(selectImage(k));
        }
        say(tr("every image is labelled"));
    });
    layout->addWidget(tools);
    layout->addWidget(steps);
    layout->addWidget(images);
}

// The class being drawn, and the brush.
void LabellingPanel::buildClassRow(QVBoxLayout* layout) {
    auto* classRow = new QHBoxLayout;
    classBox_ = new QComboBox(this);
    classBox_->setObjectName("labelClass");
    brush_ = new QSpinBox(this);
    brush_->setRange(1, 60);
    brush_->setValue(8);
    brush_->setSuffix(" px");
    auto* newObject = new QPushButton(tr("New object..."), this);
    classRow->addWidget(new QLabel(tr("Class"), this));
    classRow->addWidget(classBox_, 1);
    classRow->addWidget(newObject);
    classRow->addWidget(new QLabel(tr("Brush"), this));
    classRow->addWidget(brush_);
    layout->addLayout(classRow);
    connect(brush_, &QSpinBox::valueChanged, this, [this](int v) { canvas_->setBrushRadius(v); });
    connect(classBox_, &QComboBox::currentIndexChanged, this, [this] {
        if (classBox_->currentIndex() >= 0) canvas_->setCurrentClass(classBox_->currentData().toInt());
    });
    connect(newObject, &QPushButton::clicked, this, [this] {
        QString name = QInputDialog::getText(this, tr("New object"), tr("Object name:")).trimmed();
        if (!name.isEmpty()) setCurrentClass("object", name);
    });
}

// The images, the canvas and the progress line.
void LabellingPanel::buildImageArea(QVBoxLayout* layout) {
    auto* body = new QHBoxLayout;
    list_ = new QListWidget(this);
    list_->setMinimumWidth(110);
    list_->setMaximumWidth(200);
    body->addWidget(list_);
    canvas_ = new LabelCanvas(this);
    body->addWidget(canvas_, 1);
    layout->addLayout(body, 1);
    progress_ = new QLabel(tr("No test set open"), this);
    layout->addWidget(progress_);
    connect(list_, &QListWidget::currentRowChanged, this, [this](int row) {
        if (row >= 0 && row != currentImage()) selectImage(row);
    });
    connect(canvas_, &LabelCanvas::edited, this, [this](cv::Mat before, cv::Mat after) {
        undo_->push(new MaskEdit(canvas_, std::move(before), std::move(after)));
        if (int k = currentImage(); k >= 0) images_[size_t(k)].dirty = true;
        refreshList();
    });
}

LabellingPanel::~LabellingPanel() = default;

void LabellingPanel::say(const QString& m) {
    message_ = m;
    emit messageChanged(m);
}

bool LabellingPanel::openTestSet(const QString& path) {
    try {
        db::ObjectDatabase database(path.toStdString(), db::ObjectDatabase::Access::ReadWrite);
        std::vector<Image> loaded;
        for (auto& t : database.testImages(true)) {
            Image im;
            im.image = std::move(t);
            im.shown = toQImage(im.image.left);
            loaded.push_back(std::move(im));
        }
        images_ = std::move(loaded);
    } catch (const std::exception& e) {
        say(tr("cannot open the test set: %1").arg(QString::fromStdString(e.what())));
        return false;
    }
    path_ = path;
    pathEdit_->setText(path);
    list_->setCurrentRow(-1);
    refreshList();
    if (!images_.empty()) selectImage(0);
    say(tr("%1: %2").arg(path, counted(qsizetype(images_.size()), tr("test image"), tr("test images"))));
    return true;
}

bool LabellingPanel::addImages(const QStringList& files) {
    if (path_.isEmpty()) return say(tr("open a test set first")), false;
    QString failed;
    try {
        db::ObjectDatabase database(path_.toStdString(), db::ObjectDatabase::Access::ReadWrite);
        for (const auto& f : files) {
            db::TestImage t;
            t.left = readImageFile(f.toStdString(), cv::IMREAD_COLOR);
            if (t.left.empty()) {
                failed += (failed.isEmpty() ? "" : ", ") + f;
                continue;
            }
            t.name = QFileInfo(f).completeBaseName().toStdString();
            t.source = f.toStdString();
            database.addTestImage(t);
        }
    } catch (const std::exception& e) {
        say(QString::fromStdString(e.what()));
        return false;
    }
    openTestSet(path_);
    if (!failed.isEmpty()) return say(tr("not added (missing or not an image): %1").arg(failed)), false;
    return true;
}

bool LabellingPanel::addFrame(const cv::Mat& left, const cv::Mat& right, const std::string& calibrationJson,
                              const std::string& name) {
    if (path_.isEmpty()) return say(tr("open a test set first")), false;
    try {
        db::ObjectDatabase database(path_.toStdString(), db::ObjectDatabase::Access::ReadWrite);
        db::TestImage t;
        t.left = left, t.right = right, t.calibration = calibrationJson, t.name = name, t.source = "live source";
        database.addTestImage(t);
    } catch (const std::exception& e) {
        say(QString::fromStdString(e.what()));
        return false;
    }
    openTestSet(path_);
    selectImage(imageCount() - 1);
    return true;
}

bool LabellingPanel::addSnapshotsOf(const QString& source, const QString& object, int count) {
    if (path_.isEmpty()) return say(tr("open a test set first")), false;
    try {
        db::ObjectDatabase src(source.toStdString(), db::ObjectDatabase::Access::ReadOnly);
        auto images = snapshotImagesFor(src, object.toStdString(), count);
        db::ObjectDatabase database(path_.toStdString(), db::ObjectDatabase::Access::ReadWrite);
        for (const auto& t : images) database.addTestImage(t);
        say(tr("%1 of '%2' added: segment the object in each, then Build manual database")
                .arg(counted(qsizetype(images.size()), tr("snapshot"), tr("snapshots")), object));
    } catch (const std::exception& e) {
        say(QString::fromStdString(e.what()));
        return false;
    }
    openTestSet(path_);
    return true;
}

bool LabellingPanel::attempt(const std::function<QString()>& work) {
    try {
        say(work());
        return true;
    } catch (const std::exception& e) {
        say(QString::fromStdString(e.what()));
        return false;
    }
}

bool LabellingPanel::buildManualDatabase(const QString& source, const QString& out) {
    return attempt([&] {
        if (int k = currentImage(); k >= 0 && images_[size_t(k)].dirty) save();
        db::ObjectDatabase src(source.toStdString(), db::ObjectDatabase::Access::ReadOnly);
        db::ObjectDatabase set(path_.toStdString(), db::ObjectDatabase::Access::ReadOnly);
        db::ObjectDatabase manual(out.toStdString(), db::ObjectDatabase::Access::ReadWrite);
        int n = heft::buildManualDatabase(src, set.testImages(true), manual);
        return tr("manual database %1: %2 hand-segmented snapshots").arg(out).arg(n);
    });
}

void LabellingPanel::setKnownObjects(const QStringList& names) {
    known_ = names;
    refreshClasses();
}

int LabellingPanel::imageCount() const { return int(images_.size()); }
int LabellingPanel::currentImage() const { return list_->currentRow(); }

void LabellingPanel::refreshList() {
    int unlabelled = 0;
    QSignalBlocker block(list_);
    int row = list_->currentRow();
    list_->clear();
    for (const auto& im : images_) {
        bool labelled = !im.image.labels.empty();
        unlabelled += !labelled;
        list_->addItem(QString("%1 %2%3").arg(labelled ? "  " : "\u2022 ", QString::fromStdString(im.image.name),
                                              im.dirty ? tr(" (unsaved)") : QString()));
    }
    list_->setCurrentRow(row);
    progress_->setText(images_.empty() ? tr("No test images") : tr("image %1 of %2, %3 unlabelled (\u2022)")
                                                                    .arg(row + 1).arg(images_.size()).arg(unlabelled));
}

void LabellingPanel::refreshClasses() {
    QSignalBlocker block(classBox_);
    QString current = classBox_->currentText();
    classBox_->clear();
    for (const auto& [v, c] : classes_)
        classBox_->addItem(c.first == "object" ? tr("object: %1").arg(QString::fromStdString(c.second))
                                               : QString::fromStdString(c.first), v);
    int index = classBox_->findText(current);
    classBox_->setCurrentIndex(index >= 0 ? index : std::min(2, classBox_->count() - 1));
    if (classBox_->currentIndex() >= 0) canvas_->setCurrentClass(classBox_->currentData().toInt());
}

bool LabellingPanel::selectImage(int row) {
    if (row < 0 || row >= imageCount()) return false;
    if (int k = currentImage(); k >= 0 && k < imageCount() && k != row) {
        // Edits of the image left stay with it (unsaved) until Save.
        images_[size_t(k)].image.labels = images_[size_t(k)].dirty ? canvas_->mask().clone() : images_[size_t(k)].image.labels;
    }
    Image& im = images_[size_t(row)];
    if (!im.featuresReady) {
        ImageFeatures f = SiftExtractor(SiftParams{}).extract(im.image.left);
        for (const auto& k : f.keypoints) im.features.push_back(k.pt);
        im.featuresReady = true;
    }
    classes_.clear();
    classes_[kBackgroundClass] = {"background", ""};
    classes_[kArmClass] = {"arm", ""};
    for (const auto& [v, c] : im.image.classes) classes_[v] = {c.kind, c.object};
    for (const auto& name : known_) {
        bool have = false;
        for (const auto& [v, c] : classes_) have |= c.first == "object" && c.second == name.toStdString();
        if (!have) classes_[std::max(kFirstObjectClass, classes_.rbegin()->first + 1)] = {"object", name.toStdString()};
    }
    {
        QSignalBlocker block(list_);
        list_->setCurrentRow(row);
    }
    canvas_->setImage(im.shown, im.features);
    canvas_->setMask(im.image.labels.empty() ? cv::Mat(im.image.left.size(), CV_8U, cv::Scalar(0)) : im.image.labels);
    undo_->clear();
    refreshClasses();
    refreshList();
    return true;
}

void LabellingPanel::setCurrentClass(const QString& kind, const QString& object) {
    int value = -1;
    for (const auto& [v, c] : classes_)
        if (c.first == kind.toStdString() && (kind != "object" || c.second == object.toStdString())) value = v;
    if (value < 0) {
        if (kind != "object") return;
        value = std::max(kFirstObjectClass, classes_.rbegin()->first + 1);
        classes_[value] = {"object", object.toStdString()};
        refreshClasses();
    }
    classBox_->setCurrentIndex(classBox_->findData(value));
    canvas_->setCurrentClass(value);
}

bool LabellingPanel::save() {
    int k = currentImage();
    if (k < 0) return false;
    Image& im = images_[size_t(k)];
    std::map<int, db::LabelClass> classes;
    for (const auto& [v, c] : classes_) classes[v] = {c.first, c.second};
    try {
        db::ObjectDatabase database(path_.toStdString(), db::ObjectDatabase::Access::ReadWrite);
        database.setLabels(im.image.id, canvas_->mask(), classes, "operator");
    } catch (const std::exception& e) {
        say(tr("not saved: %1").arg(QString::fromStdString(e.what())));
        return false;
    }
    im.image.labels = canvas_->mask().clone(), im.image.classes = classes, im.dirty = false;
    refreshList();
    say(tr("labels of '%1' saved").arg(QString::fromStdString(im.image.name)));
    return true;
}

bool LabellingPanel::exportLabels(const QString& dir) {
    std::vector<db::TestImage> all;
    for (const auto& im : images_) all.push_back(im.image);
    return attempt([&] {
        int n = heft::exportLabels(all, dir.toStdString());
        return tr("%1 label masks exported to %2").arg(n).arg(dir);
    });
}

bool LabellingPanel::importLabels(const QString& dir) {
    try {
        std::vector<LabelFile> files = readLabelFiles(dir.toStdString());
        std::vector<db::LabelWrite> writes;
        for (auto& f : files) {
            int64_t id = 0;
            for (const auto& im : images_)
                if (im.image.name == f.image) id = im.image.id;
            if (!id) throw Error(path_.toStdString() + " has no test image named '" + f.image + "' (nothing was imported)");
            writes.push_back({id, f.mask, f.classes, f.labelledBy});
        }
        db::ObjectDatabase database(path_.toStdString(), db::ObjectDatabase::Access::ReadWrite);
        database.setLabels(writes);
        int row = currentImage();
        openTestSet(path_);
        selectImage(row);
        say(tr("%1 imported").arg(counted(qsizetype(writes.size()), tr("label mask"), tr("label masks"))));
        return true;
    } catch (const std::exception& e) {
        say(QString::fromStdString(e.what()));
        return false;
    }
}

void LabellingPanel::grabCut() {
    int k = currentImage();
    if (k < 0) return;
    int value = classBox_->currentData().toInt();
    cv::Mat mask = canvas_->mask();
    if (cv::countNonZero(mask == value) == 0)
        return say(tr("grab-cut needs a stroke of the class first (brush or polygon)"));
    cv::Mat result;
    try {
        result = growStrokes(images_[size_t(k)].image.left, mask, value);  // core/label/grab_cut.h
    } catch (const std::exception& e) {
        return say(QString::fromStdString(e.what()));
    }
    cv::Mat before = mask.clone();
    canvas_->setMask(result);
    undo_->push(new MaskEdit(canvas_, before, result.clone()));
    images_[size_t(k)].dirty = true;
    refreshList();
    say(tr("grab-cut grew the strokes to %1 pixels").arg(cv::countNonZero(result == value)));
}

}  // namespace heft::ui

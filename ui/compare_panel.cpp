#include "ui/compare_panel.h"
#include "ui/compact_form.h"
#include "ui/user_paths.h"

#include "ui/background.h"
#include "core/io/json_text.h"

#include "core/db/object_database.h"
#include "core/error.h"
#include "core/io/atomic_file.h"
#include "core/recog/comparison.h"
#include "core/recog/recognizer.h"
#include "hw/settings.h"
#include "ui/counted.h"
#include "ui/image_convert.h"

#include <QApplication>
#include <QAreaSeries>
#include <QRegularExpression>
#include <QBarCategoryAxis>
#include <QBarSeries>
#include <QBarSet>
#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QLineSeries>
#include <QPainter>
#include <QPointer>
#include <QProgressBar>
#include <QPushButton>
#include <QSvgGenerator>
#include <QTableWidget>
#include <QTabWidget>
#include <QThread>
#include <QTimer>
#include <QVBoxLayout>
#include <QValueAxis>

#include <atomic>
#include <mutex>

#include <fstream>
#include <sstream>

namespace heft::ui {

struct ComparisonResult {
    QString testset;
    std::vector<TestFrame> frames;
    std::vector<db::TestImage> images;  // the labelled ones, in the frames' order (for drawing)
    DatabaseScore scores[2];
    std::unique_ptr<Recognizer> recognizers[2];
};

namespace {

// A table or image under a caption that says whose it is.
QVBoxLayout* captioned(QWidget* w, QLabel*& caption, const QString& text) {
    auto* box = new QVBoxLayout;
    caption = new QLabel(text, w->parentWidget());
    caption->setWordWrap(true);
    caption->setStyleSheet("font-weight: bold");
    box->addWidget(caption);
    box->addWidget(w, 1);
    return box;
}

}  // namespace

ComparePanel::ComparePanel(const hw::Settings& settings, QWidget* parent) : QWidget(parent), settings_(settings) {
    auto* layout = new QVBoxLayout(this);
    buildInputs(layout);
    buildButtons(layout);
    // The worker writes where it is; the panel reads it while it runs.
    progressTimer_ = new QTimer(this);
    progressTimer_->setInterval(100);
    connect(progressTimer_, &QTimer::timeout, this, &ComparePanel::showProgress);
    summary_ = new QLabel(tr("Pick two databases and a labelled test set"), this);
    summary_->setWordWrap(true);
    layout->addWidget(summary_);
    warning_ = new QLabel(this);
    warning_->setObjectName("trainingImagesWarning");
    warning_->setWordWrap(true);
    warning_->setStyleSheet("color: #b35c00; font-weight: bold");
    warning_->hide();
    layout->addWidget(warning_);
    buildResultTabs(layout);
    connect(run_, &QPushButton::clicked, this, &ComparePanel::compare);
    connect(image_, &QComboBox::currentIndexChanged, this, &ComparePanel::showMatches);
}

// The two databases and the test set, each with a browse button.
void ComparePanel::buildInputs(QVBoxLayout* layout) {
    auto* form = compactForm();
    a_ = new QLineEdit(this), b_ = new QLineEdit(this), testset_ = new QLineEdit(this);
    a_->setPlaceholderText(tr("e.g. the autonomous database (auto.heftdb)"));
    b_->setPlaceholderText(tr("e.g. the manual database (manual.heftdb)"));
    testset_->setPlaceholderText(tr("a labelled test set (testset.heftdb)"));
    // Each path with a browse button: databases to read, not to create.
    auto pathRow = [this](QLineEdit* edit, const QString& title) {
        auto* row = new QHBoxLayout;
        auto* browse = new QPushButton(tr("..."), this);
        browse->setToolTip(tr("Choose the file"));
        browse->setMaximumWidth(40);
        connect(browse, &QPushButton::clicked, this, [this, edit, title] {
            QString f = QFileDialog::getOpenFileName(this, title, edit->text().isEmpty() ? folderBeside(a_->text()) : edit->text(),
                                                     tr("Heft databases (*.heftdb);;All files (*)"));
            if (!f.isEmpty()) edit->setText(f);
        });
        row->addWidget(edit, 1);
        row->addWidget(browse);
        return row;
    };
    form->addRow(tr("Database A"), pathRow(a_, tr("Database A")));
    form->addRow(tr("Database B"), pathRow(b_, tr("Database B")));
    form->addRow(tr("Test set"), pathRow(testset_, tr("Labelled test set")));
    form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
    form->setRowWrapPolicy(QFormLayout::WrapLongRows);
    layout->addLayout(form);
}

// Compare, Cancel, the progress bar, and saving the plots and numbers.
void ComparePanel::buildButtons(QVBoxLayout* layout) {
    auto* row = new QHBoxLayout;
    run_ = new QPushButton(tr("Compare"), this);
    auto* plots = new QPushButton(tr("Save plots..."), this);
    auto* numbers = new QPushButton(tr("Save numbers..."), this);
    row->addWidget(run_);
    cancel_ = new QPushButton(tr("Cancel"), this);
    cancel_->setObjectName("cancelComparison");
    cancel_->setEnabled(false);
    connect(cancel_, &QPushButton::clicked, this, &ComparePanel::cancel);
    row->addWidget(cancel_);
    progress_ = new QProgressBar(this);
    progress_->setObjectName("comparisonProgress");
    progress_->setVisible(false);
    row->addWidget(progress_, 1);
    row->addStretch(0);
    layout->addLayout(row);
    auto* saveRow = new QHBoxLayout;  // a row of its own: the dock fits a 1024-pixel screen
    saveRow->addStretch(1);
    saveRow->addWidget(plots);
    saveRow->addWidget(numbers);
    layout->addLayout(saveRow);
    connect(plots, &QPushButton::clicked, this, [this] {
        QString d = QFileDialog::getExistingDirectory(this, tr("Save the plots to"), folderBeside(a_->text()));
        if (!d.isEmpty()) savePlots(d);
    });
    connect(numbers, &QPushButton::clicked, this, [this] {
        QString f = QFileDialog::getSaveFileName(this, tr("Save the numbers"), pathBeside(a_->text(), "compare.json"), tr("JSON (*.json)"));
        if (!f.isEmpty()) saveNumbers(f, QString(f).replace(QRegularExpression("\\.json$"), "") + ".csv");
    });
}

// The results: per object, the Figure 8 curve, the confusion matrices, the matches drawn.
void ComparePanel::buildResultTabs(QVBoxLayout* layout) {
    tabs_ = new QTabWidget(this);
    bars_ = new QChartView(this), curve_ = new QChartView(this);
    bars_->setRenderHint(QPainter::Antialiasing), curve_->setRenderHint(QPainter::Antialiasing);
    for (auto* chart : {bars_, curve_}) chart->setMinimumSize(240, 200);  // the charts take what the dock gives
    tabs_->addTab(bars_, tr("Per object"));
    tabs_->addTab(curve_, tr("Figure 8"));
    auto* confusion = new QWidget(this);
    auto* cl = new QHBoxLayout(confusion);
    confusionA_ = new QTableWidget(confusion), confusionB_ = new QTableWidget(confusion);
    cl->addLayout(captioned(confusionA_, captions_[0], tr("A")), 1), cl->addLayout(captioned(confusionB_, captions_[1], tr("B")), 1);
    auto* confusionNote = new QLabel(tr("Rows: the object shown; columns: the object detected (test images)"), confusion);
    confusionNote->setWordWrap(true);
    auto* confusionPage = new QWidget(this);
    auto* cp = new QVBoxLayout(confusionPage);
    cp->setContentsMargins(0, 0, 0, 0);
    cp->addWidget(confusion, 1);
    cp->addWidget(confusionNote);
    tabs_->addTab(confusionPage, tr("Confusion"));
    auto* matches = new QWidget(this);
    auto* ml = new QVBoxLayout(matches);
    image_ = new QComboBox(matches);
    ml->addWidget(image_);
    auto* pair = new QHBoxLayout;
    matchesA_ = new QLabel(matches), matchesB_ = new QLabel(matches);
    for (auto* l : {matchesA_, matchesB_}) {
        l->setAlignment(Qt::AlignCenter), l->setMinimumSize(160, 120);
        l->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Ignored);  // the drawn pixmap must not set the panel's minimum
    }
    pair->addLayout(captioned(matchesA_, captions_[2], tr("A")), 1), pair->addLayout(captioned(matchesB_, captions_[3], tr("B")), 1);
    ml->addLayout(pair, 1);
    auto* legend = new QLabel(tr("green: matched to the right object; red: to another object; orange: a background or "
                                 "arm feature matched (false); grey: an object feature not matched"), matches);
    legend->setWordWrap(true);
    ml->addWidget(legend);
    tabs_->addTab(matches, tr("Matches"));
    // The charts take the height that is left, whatever their size hint: in a scrolling dock a
    // hint would make the panel taller than the dock.
    tabs_->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Ignored);
    tabs_->setMinimumHeight(260);
    layout->addWidget(tabs_, 1);
}

ComparePanel::~ComparePanel() = default;

void ComparePanel::setInputs(const QString& a, const QString& b, const QString& testset) {
    a_->setText(a), b_->setText(b), testset_->setText(testset);
}

void ComparePanel::suggestInputs(const QString& database, const QString& testset) {
    if (a_->text().isEmpty()) a_->setText(database);
    if (testset_->text().isEmpty()) testset_->setText(testset);
}

const DatabaseScore* ComparePanel::score(int which) const {
    return result_ && which >= 0 && which < 2 ? &result_->scores[which] : nullptr;
}

// Where a comparison's worker is: its phase and step, and whether it is asked to stop.
struct ComparisonProgress {
    std::mutex mutex;
    QString phase;
    size_t done = 0, total = 0;
    std::atomic<bool> cancelled{false};
    // Called by the worker after each step: records it, and ends the work when cancelled.
    void step(const QString& what, size_t d, size_t t) {
        if (cancelled) throw Error("comparison cancelled: nothing compared");
        std::lock_guard lock(mutex);
        phase = what, done = d, total = t;
    }
};

void ComparePanel::compare() {
    if (running_) return;
    running_ = true;
    run_->setEnabled(false);
    cancel_->setEnabled(true);
    summary_->setText(tr("scoring both databases on the test set..."));
    std::string a = a_->text().toStdString(), b = b_->text().toStdString(), t = testset_->text().toStdString();
    SiftParams sift = settings_.sift;
    StereoParams stereo = settings_.stereo;
    RecognitionParams recog = settings_.recog;
    auto r = std::make_shared<ComparisonResult>();
    auto error = std::make_shared<QString>();
    progressState_ = std::make_shared<ComparisonProgress>();
    auto progress = progressState_;
    progress_->setRange(0, 0), progress_->setFormat(tr("opening")), progress_->setVisible(true);
    progressTimer_->start();
    runInBackground(this, [r, error, progress, a, b, t, sift, stereo, recog] {
        try {
            // Open everything first: a bad file is reported before any work is done.
            db::ObjectDatabase da(a, db::ObjectDatabase::Access::ReadOnly), dbb(b, db::ObjectDatabase::Access::ReadOnly);
            r->testset = QString::fromStdString(t);
            r->frames = loadTestSet(t, sift, stereo, [&](size_t d, size_t n) { progress->step(tr("test images"), d, n); });
            for (auto& img : db::ObjectDatabase(t, db::ObjectDatabase::Access::ReadOnly).testImages(true))
                if (!img.labels.empty()) r->images.push_back(std::move(img));
            const db::ObjectDatabase* dbs[2] = {&da, &dbb};
            for (int i = 0; i < 2; ++i) {
                const QString which = i == 0 ? tr("scoring A") : tr("scoring B");
                r->scores[i] = scoreDatabase(*dbs[i], r->frames, recog, i == 0,
                                             [&](size_t d, size_t n) { progress->step(which, d, n); });
                r->scores[i].trainingImages = testImagesTaughtFrom(*dbs[i], r->images);
                r->recognizers[i] = std::make_unique<Recognizer>(dbs[i]->objectFeatures(), recog);
                progress->step(which, 1, 1);  // a cancel between the databases is seen here
            }
        } catch (const std::exception& e) {
            *error = QString::fromStdString(e.what());
        }
    }, [this, r, error] {
        running_ = false;
        run_->setEnabled(true);
        cancel_->setEnabled(false);
        progressTimer_->stop();
        progress_->setVisible(false);
        progressState_.reset();
        if (!error->isEmpty()) {
            summary_->setText(tr("Not compared: %1").arg(*error));
            emit finished(false, *error);
            return;
        }
        result_ = r;
        present();
        emit finished(true, summary_->text());
    });
}

void ComparePanel::cancel() {
    if (progressState_) progressState_->cancelled = true;
    cancel_->setEnabled(false);
    summary_->setText(tr("cancelling the comparison..."));
}

void ComparePanel::showProgress() {
    if (!progressState_) return;
    std::lock_guard lock(progressState_->mutex);
    if (progressState_->total == 0) return;
    progress_->setRange(0, int(progressState_->total));
    progress_->setValue(int(progressState_->done));
    progress_->setFormat(tr("%1: %v / %m").arg(progressState_->phase));
}

void ComparePanel::present() {
    presentSummary();
    presentBars();
    presentCurve();
    presentConfusion();
    QSignalBlocker block(image_);
    image_->clear();
    for (const auto& f : result_->frames) image_->addItem(QString::fromStdString(f.name));
    showMatches(0);
    tabs_->setCurrentIndex(1);  // the paper's figure first
}

void ComparePanel::presentSummary() {
    const auto& A = result_->scores[0];
    const auto& B = result_->scores[1];
    summary_->setText(tr("A %1: detected %2 [%3, %4], false %5\nB %6: detected %7 [%8, %9], false %10  (%11 test images)")
                          .arg(QString::fromStdString(A.path)).arg(A.score.detected.mean, 0, 'f', 3)
                          .arg(A.score.detected.lo, 0, 'f', 3).arg(A.score.detected.hi, 0, 'f', 3)
                          .arg(A.score.falseRate, 0, 'f', 4)
                          .arg(QString::fromStdString(B.path)).arg(B.score.detected.mean, 0, 'f', 3)
                          .arg(B.score.detected.lo, 0, 'f', 3).arg(B.score.detected.hi, 0, 'f', 3)
                          .arg(B.score.falseRate, 0, 'f', 4).arg(result_->frames.size()));
    // A database scored on its own training images scores too well: say so where the numbers are.
    QStringList warnings;
    for (int i = 0; i < 2; ++i) {
        const auto& s = result_->scores[i];
        const QString which = i == 0 ? tr("A") : tr("B");
        if (!s.trainingImages.empty())
            warnings << tr("Warning: %1 of the test set are snapshots %2 was taught from (first: %3): its score is optimistic")
                            .arg(counted(qsizetype(s.trainingImages.size()), tr("image"), tr("images")), which,
                                 QString::fromStdString(s.trainingImages.front()));
        const QString path = QString::fromStdString(s.path);
        for (int k : {i, i + 2}) captions_[k]->setText(tr("%1: %2").arg(which, isServerDatabase(path) ? path : QFileInfo(path).fileName()));
    }
    warning_->setText(warnings.join('\n'));
    warning_->setVisible(!warnings.isEmpty());
}

void ComparePanel::presentBars() {
    const auto& A = result_->scores[0];
    const auto& B = result_->scores[1];
    // Per object: detected fraction of each database.
    auto* chart = new QChart;
    barSeries_ = new QBarSeries;
    QStringList objects;
    for (const auto& o : A.score.perObject) objects << QString::fromStdString(o.object);
    for (const auto& o : B.score.perObject)
        if (!objects.contains(QString::fromStdString(o.object))) objects << QString::fromStdString(o.object);
    for (int i = 0; i < 2; ++i) {
        const auto& s = result_->scores[i];
        auto* set = new QBarSet(i == 0 ? tr("A") : tr("B"));
        for (const auto& name : objects) {
            double v = 0;
            for (const auto& o : s.score.perObject)
                if (QString::fromStdString(o.object) == name && o.features) v = double(o.matchedRight) / o.features;
            *set << v;
        }
        *set << s.score.falseRate;  // the last category: background and arm features matched
        barSeries_->append(set);
    }
    chart->addSeries(barSeries_);
    auto* cats = new QBarCategoryAxis;
    cats->append(objects);
    cats->append(tr("false matches"));
    chart->addAxis(cats, Qt::AlignBottom);
    barSeries_->attachAxis(cats);
    auto* yb = new QValueAxis;
    yb->setRange(0, 1);
    yb->setTitleText(tr("fraction of features"));
    chart->addAxis(yb, Qt::AlignLeft);
    barSeries_->attachAxis(yb);
    chart->setTitle(tr("Per object; false matches of background features: A %1%, B %2%")
                        .arg(100 * A.score.falseRate, 0, 'f', 2).arg(100 * B.score.falseRate, 0, 'f', 2));
    QChart* old = bars_->chart();
    bars_->setChart(chart);
    delete old;
}

void ComparePanel::presentCurve() {
    const auto& A = result_->scores[0];
    const auto& B = result_->scores[1];
    // Figure 8: A's curve with its 95% band, B as a line.
    auto* fig = new QChart;
    curveA_ = new QLineSeries;
    curveA_->setName(tr("A (autonomous): detected"));
    auto* lo = new QLineSeries, *hi = new QLineSeries;
    for (size_t k = 0; k < A.bySnapshots.size(); ++k) {
        const auto& c = A.bySnapshots[k].detected;
        curveA_->append(double(k + 1), c.mean), lo->append(double(k + 1), c.lo), hi->append(double(k + 1), c.hi);
    }
    auto* band = new QAreaSeries(hi, lo);
    band->setName(tr("A: 95% confidence"));
    band->setColor(QColor(60, 130, 220, 60));
    band->setBorderColor(QColor(60, 130, 220, 90));
    lineB_ = new QLineSeries;
    lineB_->setName(tr("B (e.g. manual): detected"));
    double last = std::max<double>(1, double(A.bySnapshots.size()));
    lineB_->append(1, B.score.detected.mean), lineB_->append(last, B.score.detected.mean);
    QPen dashed(QColor(220, 90, 40));
    dashed.setStyle(Qt::DashLine), dashed.setWidthF(2);
    lineB_->setPen(dashed);
    fig->addSeries(band), fig->addSeries(curveA_), fig->addSeries(lineB_);
    auto* x = new QValueAxis;
    x->setRange(1, last), x->setTitleText(tr("snapshots per object")), x->setLabelFormat("%d");
    auto* y = new QValueAxis;
    y->setRange(0, 1), y->setTitleText(tr("detected fraction"));
    fig->addAxis(x, Qt::AlignBottom), fig->addAxis(y, Qt::AlignLeft);
    for (auto* s : std::initializer_list<QAbstractSeries*>{band, curveA_, lineB_}) s->attachAxis(x), s->attachAxis(y);
    fig->setTitle(tr("Figure 8: recognition vs snapshots"));
    QChart* old = curve_->chart();
    curve_->setChart(fig);
    delete old;
}

void ComparePanel::presentConfusion() {
    // Confusion matrices: rows the object shown, columns the object detected (images).
    QTableWidget* tables[2] = {confusionA_, confusionB_};
    for (int i = 0; i < 2; ++i) {
        const auto& s = result_->scores[i].score;
        QTableWidget* t = tables[i];
        t->clear();
        t->setRowCount(int(s.confusionNames.size())), t->setColumnCount(int(s.confusionNames.size()));
        QStringList names;
        for (const auto& n : s.confusionNames) names << QString::fromStdString(n);
        t->setHorizontalHeaderLabels(names), t->setVerticalHeaderLabels(names);
        for (size_t r = 0; r < s.confusion.size(); ++r)
            for (size_t c = 0; c < s.confusion[r].size(); ++c)
                t->setItem(int(r), int(c), new QTableWidgetItem(QString::number(s.confusion[r][c])));
        t->setToolTip(i == 0 ? tr("A: rows the object shown, columns the objects detected") : tr("B: the same"));
    }
}

void ComparePanel::showMatches(int index) {
    if (!result_ || index < 0 || index >= int(result_->frames.size())) return;
    const TestFrame& f = result_->frames[size_t(index)];
    QLabel* out[2] = {matchesA_, matchesB_};
    for (int i = 0; i < 2; ++i) {
        Recognition r = result_->recognizers[i]->recognize(f.scene);
        const auto& names = result_->recognizers[i]->objectNames();
        QImage img = toQImage(result_->images[size_t(index)].left).convertToFormat(QImage::Format_RGB32);
        QPainter p(&img);
        for (size_t k = 0; k < f.truthObject.size(); ++k) {
            int m = r.recognizedObject[k];
            QColor c;
            if (f.truthObject[k].empty()) {
                if (m < 0) continue;
                c = QColor(255, 150, 0);
            } else if (m < 0) c = QColor(160, 160, 160);
            else c = names[size_t(m)] == f.truthObject[k] ? QColor(60, 220, 90) : QColor(230, 40, 40);
            p.setPen(QPen(c, 2));
            p.drawEllipse(QPointF(f.scene.points[k].x, f.scene.points[k].y), 4, 4);
        }
        p.end();
        out[i]->setPixmap(QPixmap::fromImage(img).scaled(out[i]->size(), Qt::KeepAspectRatio, Qt::SmoothTransformation));
        out[i]->setToolTip(i == 0 ? tr("A's matches") : tr("B's matches"));
    }
}

bool ComparePanel::savePlots(const QString& dir) {
    if (!result_) return false;
    QDir().mkpath(dir);
    const std::pair<QChartView*, const char*> plots[] = {{bars_, "per-object"}, {curve_, "figure8"}};
    for (const auto& [view, name] : plots) {
        if (!view->grab().save(QDir(dir).filePath(QString(name) + ".png"))) return false;
        QSvgGenerator svg;
        svg.setFileName(QDir(dir).filePath(QString(name) + ".svg"));
        svg.setSize(view->size());
        svg.setViewBox(QRect(QPoint(0, 0), view->size()));
        QPainter p(&svg);
        view->render(&p);
    }
    summary_->setText(summary_->text().section("\n\n", 0, 0) + tr("\n\nplots saved to %1 (PNG and SVG)").arg(dir));
    return true;
}

bool ComparePanel::saveNumbers(const QString& jsonPath, const QString& csvPath) {
    if (!result_) return false;
    nlohmann::json dbs = nlohmann::json::array();
    for (const auto& s : result_->scores) dbs.push_back(databaseScoreJson(s));
    nlohmann::json doc = {{"testset", result_->testset.toStdString()}, {"test_images", result_->frames.size()}, {"databases", dbs}};
    std::ostringstream csv;
    csv << "database,object,features,matched_right,matched_wrong,detected_fraction,images,detected_in\n";
    for (const auto& s : result_->scores)
        for (const auto& o : s.score.perObject)
            csv << '"' << s.path << "\",\"" << o.object << "\"," << o.features << ',' << o.matchedRight << ',' << o.matchedWrong
                << ',' << (o.features ? double(o.matchedRight) / o.features : 0.0) << ',' << o.images << ',' << o.detectedIn << '\n';
    try {
        writeFileAtomically(jsonPath.toStdString(), jsonText(doc, 2) + "\n");
        writeFileAtomically(csvPath.toStdString(), csv.str());
    } catch (const Error&) {
        return false;
    }
    return true;
}

}  // namespace heft::ui

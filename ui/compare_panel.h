#pragma once
// Comparison mode: two object databases scored with the same recognizer on one labelled test set
// (what `heft compare` computes), side by side: per-object detected fraction as bars, the Figure 8
// curve of the first database (detected fraction vs snapshots, 95% band) with the second's line,
// the confusion matrices, and any test image with both databases' matches drawn over it. Plots
// export as PNG and SVG, the numbers as JSON (heft compare's layout) and CSV.
#include <QString>
#include <QWidget>

#include <memory>

class QComboBox;
class QLabel;
class QVBoxLayout;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QTimer;
class QTableWidget;
class QTabWidget;
QT_FORWARD_DECLARE_CLASS(QChartView)
QT_FORWARD_DECLARE_CLASS(QLineSeries)
QT_FORWARD_DECLARE_CLASS(QBarSeries)

namespace heft { struct DatabaseScore; }
namespace heft::hw { struct Settings; }

namespace heft::ui {

struct ComparisonResult;

class ComparePanel : public QWidget {
    Q_OBJECT
public:
    explicit ComparePanel(const hw::Settings& settings, QWidget* parent = nullptr);
    ~ComparePanel() override;
    void setInputs(const QString& a, const QString& b, const QString& testset);
    // Fills what the operator left empty: A with the window's database, the test set with the
    // labelling panel's.
    void suggestInputs(const QString& database, const QString& testset);
    QLabel* trainingImagesWarning() const { return warning_; }
    // Scores both on a worker thread with the window's feature and recognition parameters (copied
    // at the start); finished() reports.
    void compare();
    // Stops a comparison at its next step (a test image, a curve point): finished(false) says so.
    void cancel();
    bool running() const { return running_; }
    QProgressBar* progressBar() const { return progress_; }
    const DatabaseScore* score(int which) const;  // 0: A, 1: B; null before a comparison
    QChartView* barChart() const { return bars_; }
    QChartView* curveChart() const { return curve_; }
    QLineSeries* curveSeries() const { return curveA_; }
    QLineSeries* secondLine() const { return lineB_; }
    QBarSeries* barSeries() const { return barSeries_; }
    QLabel* summary() const { return summary_; }
    // Draws both databases' matches on test image `index`.
    void showMatches(int index);
    bool savePlots(const QString& dir);
    bool saveNumbers(const QString& jsonPath, const QString& csvPath);

signals:
    void finished(bool ok, QString message);

private:
    void buildInputs(QVBoxLayout* layout);
    void buildButtons(QVBoxLayout* layout);
    void buildResultTabs(QVBoxLayout* layout);
    void present();
    // present()'s parts: the summary and warnings, the per-object bars, Figure 8's curves, the
    // confusion matrices.
    void presentSummary();
    void presentBars();
    void presentCurve();
    void presentConfusion();
    void showProgress();
    QLineEdit *a_, *b_, *testset_;
    QPushButton* run_;
    QPushButton* cancel_;
    QProgressBar* progress_;
    QTimer* progressTimer_;
    std::shared_ptr<struct ComparisonProgress> progressState_;
    QLabel* summary_;
    QLabel* warning_;
    QLabel* captions_[4] = {};  // A and B over the confusion tables, then over the matches
    QTabWidget* tabs_;
    QChartView *bars_, *curve_;
    QLineSeries *curveA_ = nullptr, *lineB_ = nullptr;
    QBarSeries* barSeries_ = nullptr;
    QTableWidget *confusionA_, *confusionB_;
    QComboBox* image_;
    QLabel *matchesA_, *matchesB_;
    std::shared_ptr<ComparisonResult> result_;
    const hw::Settings& settings_;
    bool running_ = false;
};

}  // namespace heft::ui

#pragma once
// The result of `heft experiment aspects` as a plot (issue 22): per teaching motion, the fraction
// of the object's features recognised at each yaw of the wrist (the mean over objects, at pitch 0
// and over every pitch), against the 60% the all-aspect model must reach at every yaw.
#include <QString>
#include <QWidget>

class QChartView;
class QLabel;

namespace heft::ui {

class AspectsPlot : public QWidget {
    Q_OBJECT
public:
    explicit AspectsPlot(QWidget* parent = nullptr);
    // Reads an aspects JSON result; false (and a message in the plot's place) when it is not one.
    bool load(const QString& jsonFile);
    int seriesCount() const;

private:
    QChartView* view_ = nullptr;
    QLabel* summary_ = nullptr;
};

}  // namespace heft::ui

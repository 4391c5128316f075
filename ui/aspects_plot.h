#pragma once
// The typed result of the aspects experiment (hw/experiments/aspects_experiment.h) as a plot (issue 22): per teaching motion, the fraction
// of the object's features recognised at each yaw of the wrist (the mean over objects, at pitch 0
// and over every pitch), against the 60% the all-aspect model must reach at every yaw.
#include "hw/experiments/aspects_experiment.h"

#include <QString>
#include <QWidget>

class QChartView;
class QLabel;

namespace heft::ui {

class AspectsPlot : public QWidget {
    Q_OBJECT
public:
    explicit AspectsPlot(QWidget* parent = nullptr);
    void show(const hw::experiments::AspectsResult& result);
    // Reads a saved result (`heft experiment aspects --json`); false, and the reason in the plot's
    // place, when it is not one.
    bool load(const QString& jsonFile);
    using QWidget::show;
    int seriesCount() const;

private:
    QChartView* view_ = nullptr;
    QLabel* summary_ = nullptr;
};

}  // namespace heft::ui

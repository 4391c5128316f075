#include "ui/aspects_plot.h"

#include "core/error.h"
#include "core/io/json_strict.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <optional>

#include <QChart>
#include <QChartView>
#include <QLabel>
#include <QLineSeries>
#include <QMap>
#include <QPen>
#include <QValueAxis>
#include <QVBoxLayout>

namespace heft::ui {

AspectsPlot::AspectsPlot(QWidget* parent) : QWidget(parent) {
    setObjectName("aspectsPlot");
    auto* layout = new QVBoxLayout(this);
    view_ = new QChartView(this);
    view_->setRenderHint(QPainter::Antialiasing);
    view_->setMinimumSize(480, 320);
    summary_ = new QLabel(this);
    summary_->setWordWrap(true);
    summary_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(view_, 1);
    layout->addWidget(summary_);
}

int AspectsPlot::seriesCount() const { return view_->chart() ? int(view_->chart()->series().size()) : 0; }

namespace {

QString number(const std::optional<double>& v, int decimals) {
    return v ? QString::number(*v, 'f', decimals) : QObject::tr("n/a");
}

// The result's summary, a line per motion and object.
QStringList summaryLines(const hw::experiments::AspectsResult& result) {
    QStringList lines;
    for (const auto& m : result.motions) {
        const QString motion = QString::fromStdString(m.motion);
        for (const auto& s : m.objects)
            lines << QObject::tr("  %1 %2: least over yaw %3 (every pitch), %4 at pitch 0; median pose error %5 mm, %6 deg")
                         .arg(motion, QString::fromStdString(s.object), number(s.minDetectedOverYaw, 2),
                              number(s.minDetectedAtPitch0, 2), number(s.medianPoseError_mm, 1), number(s.medianPoseError_deg, 1));
        lines << QObject::tr("%1: detected %2 over every view, false matches %3%")
                     .arg(motion).arg(m.detected, 0, 'f', 3).arg(100 * m.falseRate, 0, 'f', 2);
    }
    return lines;
}

}  // namespace

bool AspectsPlot::load(const QString& jsonFile) {
    try {
        const std::string path = jsonFile.toStdString();
        std::ifstream in(path, std::ios::binary);
        if (!in) throw Error(path + ": cannot be read");
        std::optional<nlohmann::json> doc = parseJsonStrict(in, path);
        if (!doc) throw Error(path + " is not JSON");
        show(hw::experiments::aspectsFromJson(*doc, path));
        return true;
    } catch (const std::exception& e) {
        summary_->setText(QString::fromStdString(e.what()));
        return false;
    }
}

void AspectsPlot::show(const hw::experiments::AspectsResult& result) {
    // motion -> yaw -> (sum, count), at pitch 0 and over every pitch
    struct Mean {
        double sum = 0;
        int n = 0;
    };
    QMap<QString, QMap<double, Mean>> atLevel, overAll;
    QStringList motions;
    for (const auto& m : result.motions) {
        const QString motion = QString::fromStdString(m.motion);
        motions << motion;
        for (const auto& row : m.views) {
            if (!row.detected) continue;  // the view showed none of the object's features
            auto add = [&](QMap<double, Mean>& means) { means[row.yaw_deg].sum += *row.detected, ++means[row.yaw_deg].n; };
            add(overAll[motion]);
            if (row.pitch_deg == 0) add(atLevel[motion]);
        }
    }
    auto* chart = new QChart;
    const QColor colours[] = {QColor(200, 80, 40), QColor(40, 110, 210), QColor(60, 160, 80)};
    int k = 0;
    double maxYaw = 330;
    for (const QString& motion : motions) {
        QColor c = colours[k++ % 3];
        for (int all = 0; all < 2; ++all) {
            const auto& means = all ? overAll[motion] : atLevel[motion];
            if (means.isEmpty()) continue;
            auto* s = new QLineSeries;
            s->setName(all ? tr("%1, every pitch").arg(motion) : tr("%1, pitch 0").arg(motion));
            for (auto it = means.begin(); it != means.end(); ++it) s->append(it.key(), it.value().sum / it.value().n), maxYaw = std::max(maxYaw, it.key());
            QPen pen(c);
            pen.setWidthF(all ? 1.5 : 2.5);
            if (all) pen.setStyle(Qt::DashLine);
            s->setPen(pen);
            s->setPointsVisible(!all);
            chart->addSeries(s);
        }
    }
    auto* goal = new QLineSeries;
    goal->setName(tr("60%: all-aspect goal at every yaw"));
    goal->append(0, 0.6), goal->append(maxYaw, 0.6);
    QPen dotted(QColor(90, 90, 90));
    dotted.setStyle(Qt::DotLine);
    goal->setPen(dotted);
    chart->addSeries(goal);
    chart->createDefaultAxes();
    for (auto* axis : chart->axes(Qt::Horizontal)) {
        static_cast<QValueAxis*>(axis)->setRange(0, maxYaw), axis->setTitleText(tr("object yaw (deg; 0: the face taught by the square)"));
        static_cast<QValueAxis*>(axis)->setTickCount(int(maxYaw / 30) + 1);
    }
    for (auto* axis : chart->axes(Qt::Vertical))
        static_cast<QValueAxis*>(axis)->setRange(0, 1), axis->setTitleText(tr("object features recognised"));
    chart->setTitle(tr("Recognition from every side: %1 objects").arg(result.options.objects));
    QChart* old = view_->chart();
    view_->setChart(chart);
    delete old;
    summary_->setText(summaryLines(result).join('\n'));
}

}  // namespace heft::ui

#include "ui/aspects_plot.h"

#include <QChart>
#include <QChartView>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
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

// The result's summary, a line per motion and object.
QStringList summaryLines(const QJsonObject& doc) {
    QStringList lines;
    for (const auto& r : doc.value("summary").toArray()) {
        QJsonObject s = r.toObject();
        if (s.value("object").toString() == "all")
            lines << QObject::tr("%1: detected %2 over every view, false matches %3%")
                         .arg(s.value("motion").toString())
                         .arg(s.value("detected").toDouble(), 0, 'f', 3)
                         .arg(100 * s.value("false").toDouble(), 0, 'f', 2);
        else
            // min_detected_over_yaw (every pitch of a yaw together) is absent from results written before it.
            lines << QObject::tr("  %1 %2: least over yaw %3 (every pitch), %4 at pitch 0; median pose error %5 mm, %6 deg")
                         .arg(s.value("motion").toString(), s.value("object").toString())
                         .arg(s.contains("min_detected_over_yaw") ? QString::number(s.value("min_detected_over_yaw").toDouble(), 'f', 2)
                                                                  : QObject::tr("n/a"))
                         .arg(s.value("min_detected_over_yaw_at_pitch_0").toDouble(), 0, 'f', 2)
                         .arg(s.value("median_pose_error_mm").toDouble(), 0, 'f', 1)
                         .arg(s.value("median_pose_error_deg").toDouble(), 0, 'f', 1);
    }
    return lines;
}

}  // namespace

bool AspectsPlot::load(const QString& jsonFile) {
    QFile f(jsonFile);
    QJsonObject doc;
    if (f.open(QIODevice::ReadOnly)) doc = QJsonDocument::fromJson(f.readAll()).object();
    if (doc.value("experiment").toString() != "aspects") {
        summary_->setText(tr("%1 is not a result of `heft experiment aspects`").arg(jsonFile));
        return false;
    }
    // motion -> yaw -> (sum, count), at pitch 0 and over every pitch
    struct Mean {
        double sum = 0;
        int n = 0;
    };
    QMap<QString, QMap<double, Mean>> atLevel, overAll;
    QStringList motions;
    for (const auto& r : doc.value("rows").toArray()) {
        QJsonObject row = r.toObject();
        QString motion = row.value("motion").toString();
        if (!motions.contains(motion)) motions << motion;
        if (row.value("detected").isNull()) continue;  // the view showed none of the object's features
        double yaw = row.value("yaw_deg").toDouble(), detected = row.value("detected").toDouble();
        auto add = [&](QMap<double, Mean>& m) { m[yaw].sum += detected, ++m[yaw].n; };
        add(overAll[motion]);
        if (row.value("pitch_deg").toDouble() == 0) add(atLevel[motion]);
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
    chart->setTitle(tr("Recognition from every side: %1 objects").arg(doc.value("objects").toInt()));
    QChart* old = view_->chart();
    view_->setChart(chart);
    delete old;
    summary_->setText(summaryLines(doc).join('\n'));
    return true;
}

}  // namespace heft::ui

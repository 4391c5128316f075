#include "ui/param_delegate.h"

#include "core/params.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QSpinBox>

#include <algorithm>
#include <climits>
#include <cmath>

namespace heft::ui {

namespace {
// The parameter's full name, kept in column 0's user data by the settings panel.
std::string nameAt(const QModelIndex& index) { return index.siblingAtColumn(0).data(Qt::UserRole).toString().toStdString(); }

double finiteOr(double v, double fallback) { return std::isfinite(v) ? v : fallback; }
}  // namespace

ParamDelegate::ParamDelegate(const ParamSet& registry, QObject* parent) : QStyledItemDelegate(parent), registry_(registry) {}

QWidget* ParamDelegate::createEditor(QWidget* parent, const QStyleOptionViewItem& option, const QModelIndex& index) const {
    std::string name = nameAt(index);
    if (name.empty() || !registry_.has(name)) return QStyledItemDelegate::createEditor(parent, option, index);
    const ParamInfo& p = registry_.info(name);
    const ParamLimits& l = p.limits;
    if (p.type == "bool" || !l.choices.empty()) {
        auto* box = new QComboBox(parent);
        if (p.type == "bool") box->addItems({"true", "false"});
        for (const auto& c : l.choices) box->addItem(QString::fromStdString(c));
        return box;
    }
    if (p.type == "integer") {
        auto* spin = new QSpinBox(parent);
        double lo = finiteOr(l.min + (l.minExclusive ? 1 : 0), INT_MIN), hi = finiteOr(l.max - (l.maxExclusive ? 1 : 0), INT_MAX);
        if (l.zeroAllowed) lo = std::min(lo, 0.0), hi = std::max(hi, 0.0);
        spin->setRange(int(std::max<double>(lo, INT_MIN)), int(std::min<double>(hi, INT_MAX)));
        return spin;
    }
    if (p.type == "real") {
        auto* spin = new QDoubleSpinBox(parent);
        double lo = finiteOr(l.min, -1e9), hi = finiteOr(l.max, 1e9);
        if (l.zeroAllowed) lo = std::min(lo, 0.0);
        spin->setRange(lo, hi);  // open bounds: the registry refuses the bound itself with its message
        return spin;
    }
    return QStyledItemDelegate::createEditor(parent, option, index);
}

void ParamDelegate::setEditorData(QWidget* editor, const QModelIndex& index) const {
    QString text = index.data(Qt::EditRole).toString();
    if (auto* box = qobject_cast<QComboBox*>(editor)) {
        box->setCurrentText(text);
    } else if (auto* spin = qobject_cast<QSpinBox*>(editor)) {
        spin->setValue(text.toInt());
    } else if (auto* dspin = qobject_cast<QDoubleSpinBox*>(editor)) {
        double v = text.toDouble();
        // About four significant digits (0.0096 shows as 0.0096000), and an untouched value is
        // never rounded by opening its editor (setModelData below).
        int magnitude = v != 0 ? int(std::floor(std::log10(std::abs(v)))) : 0;
        dspin->setDecimals(std::clamp(4 - magnitude, 2, 12));
        dspin->setSingleStep(v != 0 ? std::pow(10.0, magnitude) / 10 : 0.1);
        dspin->setValue(v);
    } else {
        QStyledItemDelegate::setEditorData(editor, index);
    }
}

void ParamDelegate::setModelData(QWidget* editor, QAbstractItemModel* model, const QModelIndex& index) const {
    if (auto* box = qobject_cast<QComboBox*>(editor)) model->setData(index, box->currentText());
    else if (auto* spin = qobject_cast<QSpinBox*>(editor)) model->setData(index, QString::number(spin->value()));
    else if (auto* dspin = qobject_cast<QDoubleSpinBox*>(editor)) {
        double before = index.data(Qt::EditRole).toString().toDouble();
        if (std::abs(dspin->value() - before) < 0.5 * std::pow(10.0, -dspin->decimals())) return;  // not edited
        model->setData(index, QString::number(dspin->value(), 'g', 12));
    }
    else QStyledItemDelegate::setModelData(editor, model, index);
}

}  // namespace heft::ui

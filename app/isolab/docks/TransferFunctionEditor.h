#pragma once
/// @file TransferFunctionEditor.h
/// @brief A transfer-function curve editor: points (value along x, opacity along y) joined by
/// straight lines over a colour bar, in the data's value range. A point is dragged with the left
/// button, added by a double-click on empty space (its colour and opacity interpolated there),
/// removed by a right-click (two stay), and, in colour mode, recoloured by a double-click on it.

#include <QWidget>

#include <optional>
#include <vector>

#include "core/VolumeRenderingSettings.h"

namespace isolab::app {

class TransferFunctionEditor : public QWidget {
    Q_OBJECT
public:
    /// @p colours: the points carry colours (the scalar transfer function); without, the editor is
    /// an opacity curve only (the gradient opacity).
    explicit TransferFunctionEditor(bool colours, QWidget* parent = nullptr);

    /// The x range shown (volume units); points outside it are kept but clamped when dragged.
    void setRange(double low, double high);
    void setPoints(const std::vector<TransferPoint>& points);
    const std::vector<TransferPoint>& points() const { return m_points; }

    /// Where point @p index is drawn (widget pixels), and the value/opacity at a widget position.
    QPointF pointPosition(int index) const;
    TransferPoint pointAt(QPointF widgetPos) const;
    /// The point drawn within a few pixels of @p widgetPos, or -1.
    int pointNear(QPointF widgetPos) const;

    QSize sizeHint() const override { return {260, 140}; }

signals:
    /// During a drag (the view follows; not yet an undo step).
    void pointsDragged(const std::vector<TransferPoint>& points);
    /// A finished edit: a drag released, a point added, removed or recoloured.
    void pointsEdited(const std::vector<TransferPoint>& points);

protected:
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;

private:
    QRectF plotRect() const;
    bool m_colours;
    double m_low = 0, m_high = 1;
    std::vector<TransferPoint> m_points;
    int m_dragging = -1;
};

}  // namespace isolab::app

#include "XcafShapes.h"

#include <map>

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <Precision.hxx>
#include <TCollection_ExtendedString.hxx>
#include <TDF_LabelSequence.hxx>
#include <TDataStd_Name.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <UnitsMethods_LengthUnit.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>

#include "OcctConvert.h"

namespace isolab::splines::detail {

namespace {

std::string shapeLocation(std::size_t index, const std::string& name) {
    return "shape " + std::to_string(index) + (name.empty() ? std::string() : " '" + name + "'");
}

/// The label's name as UTF-8, "" without one.
std::string labelName(const TDF_Label& label) {
    Handle(TDataStd_Name) attribute;
    if (!label.FindAttribute(TDataStd_Name::GetID(), attribute)) return {};
    const TCollection_ExtendedString& text = attribute->Get();
    std::string utf8(static_cast<std::size_t>(text.LengthOfCString()) + 1, '\0');
    Standard_PCharacter buffer = utf8.data();
    utf8.resize(static_cast<std::size_t>(text.ToUTF8CString(buffer)));
    return utf8;
}

/// Collects the spline geometry of one simple shape's faces and free edges.
class Extractor {
public:
    Extractor(const std::string& location) : m_location(location) {}

    void shape(const TDF_Label& label, const TopLoc_Location& placement, const std::string& name) {
        const TopoDS_Shape raw = XCAFDoc_ShapeTool::GetShape(label);
        if (raw.IsNull()) return;
        // Sub-shapes the file names itself (STEP names on faces, IGES entity names).
        std::map<const TopoDS_TShape*, std::string> ownNames;
        TDF_LabelSequence subs;
        XCAFDoc_ShapeTool::GetSubShapes(label, subs);
        for (const TDF_Label& sub : subs) {
            const std::string subName = labelName(sub);
            const TopoDS_Shape subShape = XCAFDoc_ShapeTool::GetShape(sub);
            if (!subName.empty() && !subShape.IsNull()) ownNames[subShape.TShape().get()] = subName;
        }
        const TopoDS_Shape shape = raw.Moved(placement);

        TopTools_IndexedMapOfShape faces, edges, faceEdges;
        TopExp::MapShapes(shape, TopAbs_FACE, faces);
        TopExp::MapShapes(shape, TopAbs_EDGE, edges);
        for (int i = 1; i <= faces.Extent(); ++i) TopExp::MapShapes(faces(i), TopAbs_EDGE, faceEdges);
        std::vector<TopoDS_Edge> freeEdges;
        for (int i = 1; i <= edges.Extent(); ++i) {
            const TopoDS_Edge& edge = TopoDS::Edge(edges(i));
            if (!faceEdges.Contains(edge) && !BRep_Tool::Degenerated(edge)) freeEdges.push_back(edge);
        }
        const int items = faces.Extent() + static_cast<int>(freeEdges.size());
        int item = 0;
        auto itemName = [&](const TopoDS_Shape& s) {
            ++item;
            if (auto it = ownNames.find(s.TShape().get()); it != ownNames.end()) return it->second;
            return items > 1 ? name + "[" + std::to_string(item) + "]" : name;
        };
        for (int i = 1; i <= faces.Extent(); ++i) face(TopoDS::Face(faces(i)), itemName(faces(i)));
        for (const TopoDS_Edge& e : freeEdges) edge(e, itemName(e));
    }

    Result<std::vector<SplineShape>> finish() && {
        return {std::move(m_shapes), std::move(m_warnings)};
    }

private:
    void face(const TopoDS_Face& f, const std::string& name) {
        add("face", name, [&](std::string& why) {
            double u1 = 0, u2 = 0, v1 = 0, v2 = 0;
            BRepTools::UVBounds(f, u1, u2, v1, v2);
            return surfaceToBSpline(BRep_Tool::Surface(f), u1, u2, v1, v2, why);
        });
    }

    void edge(const TopoDS_Edge& e, const std::string& name) {
        add("curve", name, [&](std::string& why) {
            double first = 0, last = 0;
            const Handle(Geom_Curve) c = BRep_Tool::Curve(e, first, last);
            return curveToBSpline(c, first, last, why);
        });
    }

    /// Converts what @p toBSpline returns (a null handle with the reason set when it cannot) and
    /// keeps it when it passes the Nurbs.h check; a warning naming it otherwise.
    template <class ToBSpline>
    void add(const char* kind, const std::string& name, ToBSpline toBSpline) {
        std::string why;
        try {
            if (const auto spline = toBSpline(why)) {
                auto nurbs = fromOcct(spline);
                if (Status ok = check(nurbs); !ok) why = "the converted spline is not valid: " + ok.errorText();
                else m_shapes.push_back({name, std::move(nurbs)});
            }
        } catch (const Standard_Failure& failure) {
            why = failureText(failure);
        }
        if (!why.empty()) skip(kind, name, why);
    }

    static Status check(const geom::NurbsCurve& c) { return geom::checkNurbsCurve(c); }
    static Status check(const geom::NurbsSurface& s) { return geom::checkNurbsSurface(s); }

    void skip(const char* kind, const std::string& name, const std::string& why) {
        m_warnings.push_back({Severity::Warning, std::string(kind) + " '" + name + "' skipped: " + why, m_location});
    }

    std::string m_location;
    std::vector<SplineShape> m_shapes;
    std::vector<Diagnostic> m_warnings;
};

/// Visits a label: an assembly's components with their placements, a simple shape's geometry.
void visit(const TDF_Label& label, const TopLoc_Location& placement, const std::string& inherited, Extractor& out, int depth) {
    if (depth > 64) return;  // a cyclic or absurdly deep assembly in a damaged file
    std::string name = labelName(label);
    if (name.empty()) name = inherited;
    if (!XCAFDoc_ShapeTool::IsAssembly(label)) {
        out.shape(label, placement, name);
        return;
    }
    TDF_LabelSequence components;
    XCAFDoc_ShapeTool::GetComponents(label, components);
    for (const TDF_Label& component : components) {
        TDF_Label referred;
        if (!XCAFDoc_ShapeTool::GetReferredShape(component, referred)) continue;
        // The product's name (the referred shape) before the instance's.
        std::string componentName = labelName(referred);
        if (componentName.empty()) componentName = labelName(component);
        if (componentName.empty()) componentName = name;
        visit(referred, placement * XCAFDoc_ShapeTool::GetLocation(component), componentName, out, depth + 1);
    }
}

}  // namespace

XcafDocument::XcafDocument() {
    XCAFApp_Application::GetApplication()->NewDocument("MDTV-XCAF", m_doc);
    XCAFDoc_DocumentTool::SetLengthUnit(m_doc, 1.0, UnitsMethods_LengthUnit_Millimeter);
}

XcafDocument::~XcafDocument() {
    if (m_doc.IsNull()) return;
    try {
        XCAFApp_Application::GetApplication()->Close(m_doc);
    } catch (const Standard_Failure&) {
        // Nothing to report from a destructor; the document is released with its handle.
    }
}

Status addShapes(XcafDocument& document, const std::vector<SplineShape>& shapes) {
    const Handle(XCAFDoc_ShapeTool) tool = XCAFDoc_DocumentTool::ShapeTool(document.get()->Main());
    for (std::size_t i = 0; i < shapes.size(); ++i) {
        const SplineShape& s = shapes[i];
        TopoDS_Shape shape;
        try {
            if (s.isCurve()) {
                BRepBuilderAPI_MakeEdge edge(toOcct(s.curve()));
                if (edge.IsDone()) shape = edge.Edge();
            } else {
                BRepBuilderAPI_MakeFace face(toOcct(s.surface()), Precision::Confusion());
                if (face.IsDone()) shape = face.Face();
            }
        } catch (const Standard_Failure& failure) {
            return Status::failure("OCCT refuses the " + std::string(s.isCurve() ? "curve" : "surface") + ": " + failureText(failure),
                                   shapeLocation(i, s.name));
        }
        if (shape.IsNull())
            return Status::failure(std::string("OCCT cannot make ") + (s.isCurve() ? "an edge of the curve" : "a face of the surface"),
                                   shapeLocation(i, s.name));
        const TDF_Label label = tool->AddShape(shape, Standard_False);
        if (!s.name.empty()) TDataStd_Name::Set(label, TCollection_ExtendedString(s.name.c_str(), Standard_True));
    }
    return Ok{};
}

Result<std::vector<SplineShape>> shapesFromDocument(const XcafDocument& document, const std::string& location) {
    const Handle(XCAFDoc_ShapeTool) tool = XCAFDoc_DocumentTool::ShapeTool(document.get()->Main());
    TDF_LabelSequence roots;
    tool->GetFreeShapes(roots);
    Extractor extractor(location);
    int index = 0;
    for (const TDF_Label& root : roots) visit(root, TopLoc_Location(), "shape " + std::to_string(++index), extractor, 0);
    return std::move(extractor).finish();
}

}  // namespace isolab::splines::detail

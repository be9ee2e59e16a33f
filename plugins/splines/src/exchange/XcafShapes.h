#pragma once
// Private to isolab::splines_exchange: SplineShapes to and from an XCAF document (OCCT's
// application framework for exchange, which carries the names STEP and IGES files hold).
#include <vector>

#include <TDocStd_Document.hxx>

#include "isolab/geom/Result.h"
#include "isolab/splines/Exchange.h"

namespace isolab::splines::detail {

/// An XCAF document, closed (and released by the application) when it goes out of scope.
class XcafDocument {
public:
    XcafDocument();  ///< a new, empty document in millimetres; throws Standard_Failure
    ~XcafDocument();
    XcafDocument(const XcafDocument&) = delete;
    XcafDocument& operator=(const XcafDocument&) = delete;
    const Handle(TDocStd_Document)& get() const { return m_doc; }
    Handle(TDocStd_Document)& get() { return m_doc; }

private:
    Handle(TDocStd_Document) m_doc;
};

/// Adds each of @p shapes (already checked) as a top-level shape named after it: a curve as an edge,
/// a surface as a face on its natural bounds. Fails naming the shape OCCT could not build.
Status addShapes(XcafDocument& document, const std::vector<SplineShape>& shapes);

/// Every face's surface and every free edge's curve of the document's shapes as NurbsCurve and
/// NurbsSurface (Exchange.h, readStep), named after their label (a sub-shape's own name first, the
/// product's name, "name[k]" when a label holds several). Geometry without an exact NURBS form
/// becomes a warning naming it. @p location prefixes the warnings (the file).
Result<std::vector<SplineShape>> shapesFromDocument(const XcafDocument& document, const std::string& location);

}  // namespace isolab::splines::detail

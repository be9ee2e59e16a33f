#pragma once
/// @file PolygonSplit.h
/// @brief The three ways of course notes Figure 16 to split an n-gon into triangles.

namespace isolab::geom {

enum class PolygonSplit {
    CentreVertex,  ///< (a) a central vertex joined to every edge: n isosceles triangles
    Fan,           ///< (b) a fan from one polygon vertex: n − 2 triangles
    Strip,         ///< (c) a strip from one edge across to the opposite edge: n − 2 triangles
};

}  // namespace isolab::geom

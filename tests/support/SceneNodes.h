#pragma once
// Scene nodes written out by hand for tests of the scene-query rules (bad scenes, animation
// tracks): a node with its id, type, name, properties and children, for Scene::reset.
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "isolab/plugin/Scene.h"

namespace isolab::test {

using NodeProperties = std::map<std::string, plugin::Value>;

inline plugin::Node sceneNode(plugin::NodeId id, std::string type, std::string name, NodeProperties properties = {},
                              std::vector<plugin::NodeId> children = {}) {
    plugin::Node n;
    n.id = id;
    n.type = std::move(type);
    n.name = std::move(name);
    n.properties = std::move(properties);
    n.children = std::move(children);
    return n;
}

}  // namespace isolab::test

# Plugins arrive with the plugin host (plugins/api); see DESIGN.md "Plugins".

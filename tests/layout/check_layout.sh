#!/usr/bin/env bash
# The layout rules of docs/system.md, checked on the sources and on what the
# build's library targets link. Exit 1 with one line per broken rule.
#   check_layout.sh SOURCE_DIR LINKS_DIR   (LINKS_DIR: <build>/layout/*.links)
set -u
src=${1:?source dir}
links=${2:?links dir}
bad=0
broken() { echo "layout: $*"; bad=1; }

# Includes of project headers ("dir/...") in the files under $1, matching $2.
includes() { grep -rEn --include='*.cpp' --include='*.h' "^[[:space:]]*#[[:space:]]*include[[:space:]]*\"($2)/" "$src/$1" 2>/dev/null; }

# Front ends reach the libraries through engine/.
while read -r hit; do [ -n "$hit" ] && broken "ui/ includes geom/, nn/ or base/ directly (front ends go through engine/): ${hit#$src/}"; done < <(includes ui 'geom|nn|base')
# The desktop app's logic stays testable without a display: only its window
# and GL renderer (ui/desktop/window.cpp, renderer_gl.cpp) include GLFW or GL.
while read -r hit; do
  [ -n "$hit" ] && broken "ui/desktop logic includes GLFW or GL (only window.cpp and renderer_gl.cpp may): ${hit#$src/}"
done < <(grep -En "^[[:space:]]*#[[:space:]]*include[[:space:]]*[<\"](GLFW|GL)/" "$src"/ui/desktop/*.cpp "$src"/ui/desktop/*.h 2>/dev/null |
         grep -Ev "/ui/desktop/(window|renderer_gl)\.cpp:")
# X11 stays in the pen pressure reader (ui/desktop/pen_pressure_x11.cpp), so
# the rest builds where there is no X11.
while read -r hit; do
  [ -n "$hit" ] && broken "ui/desktop includes X11 outside pen_pressure_x11.cpp: ${hit#$src/}"
done < <(grep -En "^[[:space:]]*#[[:space:]]*include[[:space:]]*[<\"]X11/" "$src"/ui/desktop/*.cpp "$src"/ui/desktop/*.h 2>/dev/null |
         grep -Ev "/ui/desktop/pen_pressure_x11\.cpp:")
# nn/ and geom/ know nothing of each other, of engine/ or of ui/.
while read -r hit; do [ -n "$hit" ] && broken "geom/ includes nn/, engine/, bench/ or ui/: ${hit#$src/}"; done < <(includes geom 'nn|engine|bench|ui')
while read -r hit; do [ -n "$hit" ] && broken "nn/ includes geom/, engine/, bench/ or ui/: ${hit#$src/}"; done < <(includes nn 'geom|engine|bench|ui')
# bench/ measures the libraries; nothing of ui/ belongs there.
while read -r hit; do [ -n "$hit" ] && broken "bench/ includes ui/: ${hit#$src/}"; done < <(includes bench 'ui')
# base/ is the bottom: it includes none of ours.
while read -r hit; do [ -n "$hit" ] && broken "base/ includes a project library: ${hit#$src/}"; done < <(includes base 'geom|nn|engine|bench|ui')
# The engine's run time (engine/*.{h,cpp}) never reaches the offline pipeline or the trainer.
while read -r hit; do
  [ -n "$hit" ] && broken "engine run time includes offline or training code: ${hit#$src/}"
done < <(grep -En "^[[:space:]]*#[[:space:]]*include[[:space:]]*\"(engine/offline|nn/train)/" "$src"/engine/*.cpp "$src"/engine/*.h 2>/dev/null)

# Links: the transitive closure of s2f_engine's link libraries must not hold
# the trainer or the offline library.
closure() {
  local todo=("$1") seen=" "
  while [ ${#todo[@]} -gt 0 ]; do
    local t=${todo[0]}
    todo=("${todo[@]:1}")
    case "$seen" in *" $t "*) continue ;; esac
    seen="$seen$t "
    [ -f "$links/$t.links" ] || continue
    for d in $(tr ';' ' ' < "$links/$t.links"); do todo+=("$d"); done
  done
  echo "$seen"
}
if [ ! -f "$links/s2f_engine.links" ]; then
  broken "no $links/s2f_engine.links (configure the build first)"
else
  engine_links=$(closure s2f_engine)
  for forbidden in s2f_nn_train s2f_offline; do
    case "$engine_links" in *" $forbidden "*) broken "s2f_engine links $forbidden (run time must not link the trainer)" ;; esac
  done
  geom_links=$(closure s2f_geom); nn_links=$(closure s2f_nn)
  case "$geom_links" in *" s2f_nn "*) broken "s2f_geom links s2f_nn" ;; esac
  case "$nn_links" in *" s2f_geom "*) broken "s2f_nn links s2f_geom" ;; esac
fi
[ $bad -eq 0 ] && echo "layout: all rules hold"
exit $bad

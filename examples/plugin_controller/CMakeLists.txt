# A user's own controller, built out of tree against an installed fieldtrack and loaded at run
# time:
#   cmake --install build --prefix $HOME/fieldtrack
#   cmake -S examples/plugin_controller -B build-carrot -DCMAKE_PREFIX_PATH=$HOME/fieldtrack
#   cmake --build build-carrot
#   fieldtrack run --plugin build-carrot/libcarrot.so --set controller=carrot --out runs/carrot
cmake_minimum_required(VERSION 3.25)
project(carrot_plugin LANGUAGES CXX)

find_package(fieldtrack CONFIG REQUIRED)

add_library(carrot MODULE carrot_controller.cc)
target_link_libraries(carrot PRIVATE fieldtrack::plugin)
target_compile_options(carrot PRIVATE -Wall -Wextra -Werror)

# A project that breaks the layering on purpose: the robot-side module `map` links ground truth (`world`).
# Configuring it must fail with the rule's message (checked by run_layer_violation_test.cmake).
cmake_minimum_required(VERSION 3.16)
project(layer_violation LANGUAGES CXX)
include(GNUInstallDirs)
include("${HITMAP_SOURCE_DIR}/cmake/HitmapModules.cmake")
hitmap_add_module(map DIR src/map DEPS common world)

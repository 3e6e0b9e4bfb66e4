# Tracker and assignment tests (fusion_server/tracking, common/assignment). Included from tests/fusion/CMakeLists.txt.

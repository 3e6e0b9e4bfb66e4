# Late fusion tests (fusion_server/fusion). Included from tests/fusion/CMakeLists.txt.

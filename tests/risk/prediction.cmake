# Prediction tests (risk_service/prediction). Included from tests/risk/CMakeLists.txt.

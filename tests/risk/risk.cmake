# Risk field and map tests (risk_service/risk). Included from tests/risk/CMakeLists.txt.

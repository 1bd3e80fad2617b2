# phaseplan: every target bootstraps .venv from python3 on a fresh machine.
PY ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
HOST ?= 127.0.0.1
PORT ?= 8000

.PHONY: serve test lint bench soak openapi clean venv

venv: $(STAMP)

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PY) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e '.[dev]'
	touch $(STAMP)

# WORKERS: uvicorn processes (default: PHASEPLAN_WORKERS, else one per core).
# PREBUILD: torque-limited IPOPT solvers every job worker builds before its first job
# (docs/service.md, PHASEPLAN_PREBUILD); PREBUILD= for none.
WORKERS ?=
PREBUILD ?= $(if $(PHASEPLAN_PREBUILD),$(PHASEPLAN_PREBUILD),puma560:5)
serve: $(STAMP)
	PHASEPLAN_PREBUILD='$(PREBUILD)' $(BIN)/phaseplan serve --host $(HOST) --port $(PORT) \
		$(if $(WORKERS),--workers $(WORKERS))

test: $(STAMP)
	bash tests/run.sh

lint: $(STAMP)
	$(BIN)/ruff check dynamics planners servo service tests benchmarks
	$(BIN)/mypy dynamics planners servo service

bench: $(STAMP)
	$(BIN)/python -m benchmarks.run

soak: $(STAMP)
	$(BIN)/python -m benchmarks.soak

openapi: $(STAMP)
	$(BIN)/python -m service.openapi_export openapi/openapi.json
	bash openapi/generate.sh

clean:
	rm -rf $(VENV) .pytest_cache .mypy_cache .ruff_cache

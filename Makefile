# The README's two commands, and the checks CI runs. Each target creates .venv and installs on first use.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
# The type checker reads the package as it is installed: one tree `activitykg/` whose layers are the
# repository's top-level folders (see [tool.setuptools] package-dir in pyproject.toml).
TYPECHECK := build/typecheck

.PHONY: demo test bench lint typecheck docs clean

$(BIN)/activate:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(VENV)/.installed: $(BIN)/activate pyproject.toml
	$(BIN)/python -m pip install --quiet -e '.[test,lint,docs]'
	touch $@

demo: $(VENV)/.installed
	$(BIN)/activitykg demo

test: $(VENV)/.installed
	$(BIN)/python -m pytest -q

# The fuzzing suite with many more examples than `make test` runs (tests/fuzz/mutations.py: profiles).
fuzz: $(VENV)/.installed
	ACTIVITYKG_FUZZ=fuzz $(BIN)/python -m pytest -q tests/fuzz

bench: $(VENV)/.installed
	$(BIN)/python -m benchmarks

lint: typecheck
	$(BIN)/ruff check .

# A tree of links with the package's installed layout, for tools that read source files by import path.
$(TYPECHECK)/activitykg: $(VENV)/.installed
	rm -rf $(TYPECHECK) && mkdir -p $(TYPECHECK)/activitykg
	for f in activitykg/*; do ln -s ../../../$$f $(TYPECHECK)/activitykg/; done
	for d in grounding kg ontology queries; do ln -s ../../../$$d $(TYPECHECK)/activitykg/$$d; done

typecheck: $(TYPECHECK)/activitykg
	cd $(TYPECHECK) && ../../$(BIN)/mypy --config-file ../../pyproject.toml -p activitykg

docs: $(TYPECHECK)/activitykg
	NO_MKDOCS_2_WARNING=1 $(BIN)/mkdocs build --strict --site-dir build/site

clean:
	rm -rf $(VENV) build dist activitykg-store .pytest_cache .hypothesis .mypy_cache .ruff_cache

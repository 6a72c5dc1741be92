"""``--store`` locations (issue 17, item 7): folders and http(s) URLs, and one clear line for anything else."""

from __future__ import annotations

import pytest

from activitykg.kg.locations import open_store
from activitykg.kg.remote import RemoteStore
from activitykg.kg.store import GraphStore, StoreError


@pytest.mark.parametrize("location", ["ftp://x/", "htp://127.0.0.1:7878/", "file:///var/kg", "sparql://host/",
                                      "HTTPX://host/"])
def test_other_schemes_are_refused_and_create_nothing(tmp_path, monkeypatch, location):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(StoreError, match=r"--store '.*': .*:// is not a store; give an Oxigraph folder or an "
                                         r"http\(s\) SPARQL endpoint URL"):
        open_store(location)
    assert list(tmp_path.iterdir()) == []  # no folder ./ftp:/x/


@pytest.mark.parametrize("location", ["http://[::1", "https://[not-an-address]:7878/"])
def test_malformed_urls_are_one_clear_error(tmp_path, monkeypatch, location):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(StoreError, match="not a valid URL"):
        open_store(location)
    assert list(tmp_path.iterdir()) == []


def test_folders_and_http_urls_are_stores(tmp_path):
    with open_store(tmp_path / "kg") as store:
        assert isinstance(store, GraphStore)
    with open_store("http://127.0.0.1:7878/") as remote:
        assert isinstance(remote, RemoteStore) and remote.update_url == "http://127.0.0.1:7878/update"
    with open_store(tmp_path / "with:colon") as odd:  # a colon without // is a folder name
        assert isinstance(odd, GraphStore)


def test_the_cli_says_it_in_one_line(cli, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    for command in (["query", "recordings"], ["constraints", "consistency"], ["export", "-f", "ttl", "-o", "x.ttl"]):
        code, _, err = cli(*command, "--store", "ftp://x/")
        assert code == 2 and err.startswith("activitykg: error: --store 'ftp://x/'") and err.count("\n") == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == []

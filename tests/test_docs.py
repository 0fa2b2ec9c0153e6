"""The README stays true: its generated tables are what the command prints, its pictures
plot what regenerating them plots, and each command it shows runs or is marked as an
example (no ROS)."""

import importlib.util
import json
import re
import shlex
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
README = REPO / 'README.md'
GENERATED = re.compile(r'<!-- generated: strip-model summary --markdown, part (\d) -->\n'
                       r'(.*?)\n<!-- end generated -->', re.S)
BLOCK = re.compile(r'(?:<!-- docs-test: (\w+)[^>]*-->\n)?```\n(.*?)```', re.S)


def _readme():
    return README.read_text()


def test_readme_tables_are_what_strip_model_summary_prints():
    from strip_model.params import StripParameters, kgf_to_n
    from strip_model.summary import k_crit_on_meshes, paper_comparison, readme_markdown
    tensions = [kgf_to_n(t) for t in (600, 800, 1300)]
    printed = readme_markdown(paper_comparison(StripParameters(), tensions),
                              k_crit_on_meshes(StripParameters(), tensions)).split('\n\n')
    parts = {int(n): text for n, text in GENERATED.findall(_readme())}
    assert sorted(parts) == [1, 2, 3]
    for n, text in parts.items():
        assert text == printed[n - 1], f'README part {n}: run strip-model summary --markdown'


def test_every_readme_code_block_is_marked_and_the_runnable_ones_run(tmp_path):
    blocks = BLOCK.findall(_readme())
    assert len(blocks) >= 5
    unmarked = [body.splitlines()[0] for kind, body in blocks if not kind]
    assert not unmarked, f'README code blocks without a docs-test marker: {unmarked}'
    assert {kind for kind, _ in blocks} <= {'run', 'example', 'text'}
    commands = [line.split('#', 1)[0].strip() for kind, body in blocks if kind == 'run'
                for line in body.splitlines()]
    commands = [c for c in commands if c]
    assert commands, 'no README command runs in the test'
    for command in commands:
        argv = [a.replace('/tmp/', f'{tmp_path}/') for a in shlex.split(command)]
        run = subprocess.run(argv, cwd=REPO, capture_output=True, text=True, timeout=240)
        assert run.returncode == 0, (command, run.stdout[-2000:], run.stderr[-2000:])
        assert 'Traceback' not in run.stderr


def test_readme_pictures_exist_and_plot_the_numbers_regenerating_gives():
    spec = importlib.util.spec_from_file_location('make_pictures',
                                                  REPO / 'scripts' / 'make_pictures.py')
    pictures = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(pictures)
    for name in re.findall(r'\]\((docs/img/[^)]+\.png)\)', _readme()):
        assert (REPO / name).stat().st_size > 10_000, name
    data = pictures.picture_data(pictures.sample_analysis(), pictures.mode_shapes())
    committed = json.loads(pictures.DATA.read_text())
    assert pictures.differences(data, committed) == [], \
        'the README pictures are out of date: run scripts/make_pictures.py'


def test_the_picture_check_can_fail():
    spec = importlib.util.spec_from_file_location('make_pictures',
                                                  REPO / 'scripts' / 'make_pictures.py')
    pictures = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(pictures)
    committed = json.loads(pictures.DATA.read_text())
    changed = json.loads(json.dumps(committed))
    changed['sample']['vibration_rms_m'][5][2] *= 1.01
    changed['fig5']['labels'][0] = [9, 9]
    problems = pictures.differences(changed, committed)
    assert any('vibration_rms_m' in p for p in problems) and any('labels' in p for p in problems)
    assert pictures.differences(committed, committed) == []


@pytest.mark.parametrize('page', sorted(p.name for p in (REPO / 'docs').glob('*.md')) + [
    'README.md'])
def test_docs_point_only_to_files_in_the_repository(page):
    path = REPO / ('docs' if page != 'README.md' else '') / page
    text = path.read_text()
    assert 'DESIGN.md' not in text
    for target in re.findall(r'\]\(([^)#:]+)(?:#[^)]*)?\)', text):
        assert (path.parent / target).exists(), f'{page} links to {target}, which is missing'

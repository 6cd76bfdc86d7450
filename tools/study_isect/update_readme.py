"""Writes a study run's tables (study.md) and its planes/projection speed ratio (study.json)
into the README, between the markers the README holds, so the numbers there are the ones a
command produced. Only the marked regions are generated; the prose around them is the
README's own and is edited there.

Usage: python3 tools/study_isect/update_readme.py README.md out/study
"""
import json
import re
import sys

readme_path, study_dir = sys.argv[1], sys.argv[2]
tables = open(study_dir + '/study.md').read().strip('\n')
speed = json.load(open(study_dir + '/study.json'))['speed']
ratio = speed['planes']['small_mtests_per_s'] / speed['projection']['small_mtests_per_s']

s = open(readme_path).read()
begin = re.search(r'<!-- study-tables:begin[^>]*-->\n', s)
end = s.find('<!-- study-tables:end -->')
if not begin or end < begin.end():
    sys.exit(f'{readme_path}: no <!-- study-tables:begin ... --> ... <!-- study-tables:end --> block')
s = s[:begin.end()] + tables + '\n' + s[end:]
s, n = re.subn(r'(<!-- study-ratio -->)[^<]*(<!-- /study-ratio -->)', rf'\g<1>{ratio:.2f}\g<2>', s)
if n != 1:
    sys.exit(f'{readme_path}: expected one <!-- study-ratio --> marker, found {n}')
open(readme_path, 'w').write(s)

"""Writes a study run's tables (study.md) and its planes/projection speed ratio (study.json)
into docs/intersectors.md, between the markers that document holds, so the numbers there are
the ones a command produced. Only the marked regions are generated; the prose around them is
the document's own and is edited there.

Usage: python3 tools/study_isect/update_doc.py out/study [DOC]
       (DOC defaults to docs/intersectors.md of this repository)
"""
import json
import os
import re
import sys

if len(sys.argv) not in (2, 3):
    sys.exit(__doc__.strip())
study_dir = sys.argv[1]
repo = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
doc_path = sys.argv[2] if len(sys.argv) == 3 else os.path.join(repo, 'docs', 'intersectors.md')

tables = open(study_dir + '/study.md').read().strip('\n')
speed = json.load(open(study_dir + '/study.json'))['speed']
ratio = speed['planes']['small_mtests_per_s'] / speed['projection']['small_mtests_per_s']

s = open(doc_path).read()
begin = re.search(r'<!-- study-tables:begin[^>]*-->\n', s)
end = s.find('<!-- study-tables:end -->')
if not begin or end < begin.end():
    sys.exit(f'{doc_path}: no <!-- study-tables:begin ... --> ... <!-- study-tables:end --> block')
s = s[:begin.end()] + tables + '\n' + s[end:]
s, n = re.subn(r'(<!-- study-ratio -->)[^<]*(<!-- /study-ratio -->)', rf'\g<1>{ratio:.2f}\g<2>', s)
if n != 1:
    sys.exit(f'{doc_path}: expected one <!-- study-ratio --> marker, found {n}')
open(doc_path, 'w').write(s)

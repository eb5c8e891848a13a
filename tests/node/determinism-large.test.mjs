// Determinism over the corpus (issue 9): the 2-4 MP photos. See corpus.mjs.
import { corpusPhotos, defineCorpusTests } from './corpus.mjs';
import { test } from 'node:test';
import { needData } from './support.mjs';

const LARGE = ['mate_FreshFlower.jpg', 'mate_LadyBird.jpg', 'mate_RainDrops.jpg'];
const photos = corpusPhotos().filter((f) => LARGE.includes(f));
if (photos.length === 0)
  test('corpus determinism (large photos)', (t) => {
    needData(t);
  });
// Paper-exact region growth on a 2-4 MP photo visits billions of pixels (its
// regions overlap heavily; see abstract/growth.h), minutes per photo and target,
// so here it runs with a growth budget of 3000 pixels per region: the same
// growth, ownership and flattening code, capped. The small photos run it
// paper-exact (determinism-photos.test.mjs).
defineCorpusTests(photos, { regiongrowth: ['--growth-budget', '3000'] });

// Determinism over the corpus (issue 9): the photos under 1 MP. See corpus.mjs.
import { corpusPhotos, defineCorpusTests } from './corpus.mjs';
import { test } from 'node:test';
import { needData } from './support.mjs';

const LARGE = ['mate_FreshFlower.jpg', 'mate_LadyBird.jpg', 'mate_RainDrops.jpg'];
const photos = corpusPhotos().filter((f) => !LARGE.includes(f));
if (photos.length === 0)
  test('corpus determinism (small photos)', (t) => {
    needData(t);
  });
defineCorpusTests(photos);

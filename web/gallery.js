// The example gallery: characters with recorded motions, built by the editor (it lists them and
// opens one as a new project, playing); this dialog only shows the list. Titles are set as text,
// never as markup; thumbnails are the editor's SVG (numbers only).
//
// On a first visit (nothing stored) it opens by itself, the way the start screen of the
// authors' app offers its examples, with "Start drawing" beside them; once it is closed that way,
// or an example is opened, it is remembered here and it never opens by itself again.

/** localStorage key: the first-visit gallery was closed or used. */
export const GALLERY_SEEN_KEY = 'monster-mash/gallery-seen';

/** Whether the first-visit gallery was already dismissed; unreadable storage counts as seen (a
 *  visit it cannot tell from the first is not greeted every time). */
export function gallerySeen() {
  try { return localStorage.getItem(GALLERY_SEEN_KEY) !== null; } catch (_) { return true; }
}
function markSeen() {
  try { localStorage.setItem(GALLERY_SEEN_KEY, '1'); } catch (_) { /* storage denied: nothing to remember with */ }
}

export class Gallery {
  /** `actions`: { editor(), run(json), now(), opened(), startDrawing() } */
  constructor(el, actions) {
    this.el = el;
    this.actions = actions;
    this.urls = [];
    this.firstVisit = false;
    el.querySelector('.close').addEventListener('click', () => this.hide());
    // "Start drawing": the first visit's way out (made here so the markup stays as it was).
    this.start = el.querySelector('.start-drawing') ?? document.createElement('button');
    this.start.className = 'start-drawing';
    this.start.textContent = 'Start drawing';
    this.start.hidden = true;
    this.start.addEventListener('click', () => this.hide());
    if (!this.start.parentNode) el.querySelector('.close').before(this.start);
    this.hint = el.querySelector('.hint');
    this.hintText = this.hint?.textContent ?? '';
    // Escape closes it wherever the keyboard is (the page's shortcuts never see it).
    window.addEventListener('keydown', (e) => {
      if (e.key === 'Escape' && this.shown) { e.stopPropagation(); e.preventDefault(); this.hide(); }
    }, true);
  }

  get shown() { return !this.el.hidden; }

  /** Closes it; on a first visit that is remembered, and `drawing` (closed rather than left for
   *  an example) lets the page say how to start. */
  hide({ drawing = true } = {}) {
    const wasFirst = this.firstVisit && this.shown;
    this.el.hidden = true;
    for (const u of this.urls) URL.revokeObjectURL(u);
    this.urls = [];
    if (wasFirst) {
      this.firstVisit = false;
      this.start.hidden = true;
      this.el.classList.remove('first-visit');
      if (this.hint) this.hint.textContent = this.hintText;
      markSeen();
      if (drawing) this.actions.startDrawing?.();
    }
  }

  /** `firstVisit`: opened by itself on a first visit, with "Start drawing". */
  show({ firstVisit = false } = {}) {
    const editor = this.actions.editor();
    if (!editor) return;
    this.firstVisit = firstVisit;
    this.start.hidden = !firstVisit;
    this.el.classList.toggle('first-visit', firstVisit);
    if (this.hint) {
      this.hint.textContent = firstVisit
        ? 'Welcome to Monster Mash! Open a character that already moves (each is a project of your own), or start drawing.'
        : this.hintText;
    }
    const list = this.el.querySelector('ul');
    list.replaceChildren();
    JSON.parse(editor.examplesJson()).forEach((x, i) => {
      const li = document.createElement('li');
      const open = document.createElement('button');
      open.className = 'open-example';
      open.dataset.example = x.key;
      const img = document.createElement('img');
      img.alt = '';
      img.width = 160; img.height = 120;
      if (x.thumb) {
        const url = URL.createObjectURL(new Blob([x.thumb], { type: 'image/svg+xml' }));
        this.urls.push(url);
        img.src = url;
      }
      const title = document.createElement('span');
      title.className = 'title';
      title.textContent = x.title;
      const what = document.createElement('span');
      what.className = 'what';
      what.textContent = x.what;
      open.append(img, title, what);
      open.addEventListener('click', () => {
        this.hide({ drawing: false });
        this.actions.run(editor.openExample(i, this.actions.now()));
        this.actions.opened();
      });
      li.append(open);
      list.append(li);
    });
    this.el.hidden = false;
    (firstVisit ? this.start : this.el.querySelector('.close')).focus();
  }
}

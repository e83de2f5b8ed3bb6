// The example gallery: characters with recorded motions, built by the editor (it lists them and
// opens one as a new project, playing); this dialog only shows the list. Titles are set as text,
// never as markup; thumbnails are the editor's SVG (numbers only).

export class Gallery {
  /** `actions`: { editor(), run(json), now(), opened() } */
  constructor(el, actions) {
    this.el = el;
    this.actions = actions;
    this.urls = [];
    el.querySelector('.close').addEventListener('click', () => this.hide());
    el.addEventListener('keydown', (e) => { if (e.key === 'Escape') { e.stopPropagation(); this.hide(); } });
  }

  get shown() { return !this.el.hidden; }

  hide() {
    this.el.hidden = true;
    for (const u of this.urls) URL.revokeObjectURL(u);
    this.urls = [];
  }

  show() {
    const editor = this.actions.editor();
    if (!editor) return;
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
        this.hide();
        this.actions.run(editor.openExample(i, this.actions.now()));
        this.actions.opened();
      });
      li.append(open);
      list.append(li);
    });
    this.el.hidden = false;
    this.el.querySelector('.close').focus();
  }
}

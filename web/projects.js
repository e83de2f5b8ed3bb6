// The open screen: the projects kept in this browser (thumbnail, title, date), each openable and
// deletable. Titles are set as text, never as markup.

export class ProjectsDialog {
  /** `actions`: { open(id), remove(id), newProject(), current() } */
  constructor(el, store, actions) {
    this.el = el;
    this.store = store;
    this.actions = actions;
    this.urls = [];
    el.querySelector('.close').addEventListener('click', () => this.hide());
    el.querySelector('.new').addEventListener('click', () => { this.hide(); actions.newProject(); });
    el.addEventListener('keydown', (e) => { if (e.key === 'Escape') { e.stopPropagation(); this.hide(); } });
  }

  get shown() { return !this.el.hidden; }

  hide() {
    this.el.hidden = true;
    for (const u of this.urls) URL.revokeObjectURL(u);
    this.urls = [];
  }

  async show() {
    const list = this.el.querySelector('ul');
    let projects;
    try {
      projects = await this.store.list();
    } catch (err) {
      this.actions.message(`The stored projects could not be read: ${err?.message ?? err}`);
      return;
    }
    list.replaceChildren();
    const current = this.actions.current();
    for (const p of projects) {
      const li = document.createElement('li');
      li.dataset.id = p.id;
      const open = document.createElement('button');
      open.className = 'open-project';
      const img = document.createElement('img');
      img.alt = '';
      img.width = 160; img.height = 120;
      if (p.thumb) {
        const url = URL.createObjectURL(new Blob([p.thumb], { type: 'image/svg+xml' }));
        this.urls.push(url);
        img.src = url;
      }
      const title = document.createElement('span');
      title.className = 'title';
      title.textContent = p.title || 'Untitled';
      const date = document.createElement('time');
      date.dateTime = new Date(p.updated).toISOString();
      date.textContent = new Date(p.updated).toLocaleString();
      open.append(img, title, date);
      open.addEventListener('click', () => { this.hide(); this.actions.open(p.id); });
      li.append(open);
      if (p.id === current) {
        const here = document.createElement('span');
        here.className = 'here';
        here.textContent = 'open now';
        li.append(here);
      } else {
        const del = document.createElement('button');
        del.className = 'delete-project';
        del.textContent = 'Delete';
        del.title = `Delete ${p.title || 'this untitled project'}`;
        del.addEventListener('click', async () => {
          await this.actions.remove(p.id);
          this.show();
        });
        li.append(del);
      }
      list.append(li);
    }
    if (!projects.length) {
      const li = document.createElement('li');
      li.textContent = 'No projects yet: what you draw is kept here as you go.';
      list.append(li);
    }
    this.el.hidden = false;
    this.el.querySelector('.close').focus();
  }
}

// One key table drives both the handler and the shortcut sheet (`?`).
const ctrl = (e) => e.ctrlKey || e.metaKey;
export const KEYS = [
  { keys: '1', what: 'Draw mode', command: 'draw', match: (e) => e.key === '1' && !ctrl(e) },
  { keys: '2', what: 'Inflate mode', command: 'inflate', match: (e) => e.key === '2' && !ctrl(e) },
  { keys: '3', what: 'Animate mode', command: 'animate', match: (e) => e.key === '3' && !ctrl(e) },
  { keys: '4', what: 'Redraw the selected part (keeps its depth)', command: 'redraw', match: (e) => e.key === '4' && !ctrl(e) },
  { keys: 'Ctrl+Z', what: 'Undo', command: 'undo', match: (e) => ctrl(e) && !e.shiftKey && e.key.toLowerCase() === 'z' },
  { keys: 'Ctrl+Shift+Z, Ctrl+Y', what: 'Redo', command: 'redo', match: (e) => ctrl(e) && ((e.shiftKey && e.key.toLowerCase() === 'z') || e.key.toLowerCase() === 'y') },
  { keys: 'Delete, Backspace', what: 'Delete selected parts, pins, or the selected pins\' motions (the last part if none is selected)', command: 'delete', match: (e) => e.key === 'Delete' || e.key === 'Backspace' },
  { keys: 'Ctrl+A', what: 'Select all', command: 'selectAll', match: (e) => ctrl(e) && e.key.toLowerCase() === 'a' },
  { keys: 'Esc', what: 'Cancel the stroke / deselect', command: 'deselect', match: (e) => e.key === 'Escape' },
  { keys: 'D', what: 'Duplicate the selected parts behind everything (or double-click a part; again removes the copy)', command: 'duplicate', match: (e) => !ctrl(e) && e.key.toLowerCase() === 'd' },
  { keys: 'PgUp', what: 'Move selected parts one layer nearer (Animate: shift motion ⅛ loop ahead)', command: 'layerUp', match: (e) => e.key === 'PageUp' },
  { keys: 'PgDn', what: 'Move selected parts one layer farther (Animate: shift motion ⅛ loop back)', command: 'layerDown', match: (e) => e.key === 'PageDown' },
  { keys: 'Home', what: 'Move selected parts to the front (Animate: back to the loop\'s start)', command: 'layerFront', match: (e) => e.key === 'Home' },
  { keys: 'End', what: 'Move selected parts to the back', command: 'layerBack', match: (e) => e.key === 'End' },
  { keys: 'B (or hold Alt, or right button)', what: 'Draw behind', command: 'behind', match: (e) => !ctrl(e) && e.key.toLowerCase() === 'b' },
  { keys: 'K', what: 'Pins on the back surface', command: 'backPins', match: (e) => !ctrl(e) && e.key.toLowerCase() === 'k' },
  { keys: 'V (or middle button)', what: 'Rotate the view by dragging', command: 'rotate', match: (e) => !ctrl(e) && e.key.toLowerCase() === 'v' },
  { keys: 'R', what: 'Reset pose', command: 'resetPose', match: (e) => !ctrl(e) && e.key.toLowerCase() === 'r' },
  { keys: 'F', what: 'Fit the drawing area to the window', command: 'fit', match: (e) => !ctrl(e) && e.key.toLowerCase() === 'f' },
  { keys: '0', what: 'Reset the view', command: 'resetView', match: (e) => !ctrl(e) && e.key === '0' },
  { keys: 'E', what: 'Record: the next pin drag records its motion (Animate)', command: 'record', match: (e) => !ctrl(e) && e.key.toLowerCase() === 'e' },
  { keys: 'Space', what: 'Play or pause the motions', command: 'play', match: (e) => e.key === ' ' },
  { keys: 'T', what: 'Recording mode: overwrite, average, time-scaled', command: 'recordMode', match: (e) => !ctrl(e) && e.key.toLowerCase() === 't' },
  { keys: 'M', what: 'Metronome on or off (tempo in the toolbar)', command: 'metronome', match: (e) => !ctrl(e) && e.key.toLowerCase() === 'm' },
  { keys: ']', what: 'Selected pins\' motion twice as fast', command: 'faster', match: (e) => !ctrl(e) && e.key === ']' },
  { keys: '[', what: 'Selected pins\' motion half as fast', command: 'slower', match: (e) => !ctrl(e) && e.key === '[' },
  { keys: ',', what: 'Turn the selected trajectories 15° anticlockwise', command: 'turnLeft', match: (e) => !ctrl(e) && e.key === ',' },
  { keys: '.', what: 'Turn the selected trajectories 15° clockwise', command: 'turnRight', match: (e) => !ctrl(e) && e.key === '.' },
  { keys: '<', what: 'Shrink the selected trajectories', command: 'shrink', match: (e) => !ctrl(e) && e.key === '<' },
  { keys: '>', what: 'Grow the selected trajectories', command: 'grow', match: (e) => !ctrl(e) && e.key === '>' },
  { keys: 'H', what: 'Show or hide pins and trajectories', command: 'pinsVisible', match: (e) => !ctrl(e) && e.key.toLowerCase() === 'h' },
  { keys: '+', what: 'Shift the selected pins\' motion one sample ahead', command: 'offsetLater', match: (e) => !ctrl(e) && (e.key === '+' || e.key === '=') },
  { keys: '-', what: 'Shift the selected pins\' motion one sample back', command: 'offsetEarlier', match: (e) => !ctrl(e) && (e.key === '-' || e.key === '_') },
  { keys: 'Ctrl+C', what: 'Copy the selected pin\'s motion', command: 'copyMotion', match: (e) => ctrl(e) && e.key.toLowerCase() === 'c' },
  { keys: 'Ctrl+V', what: 'Give the selected pins the copied motion', command: 'pasteMotion', match: (e) => ctrl(e) && e.key.toLowerCase() === 'v' },
  { keys: 'N', what: 'Start over (undoable)', command: 'newProject', match: (e) => !ctrl(e) && e.key.toLowerCase() === 'n' },
  { keys: 'Ctrl+O', what: 'Open a sketch', command: 'open', match: (e) => ctrl(e) && e.key.toLowerCase() === 'o' },
  { keys: 'Ctrl+S', what: 'Save the sketch', command: 'save', match: (e) => ctrl(e) && e.key.toLowerCase() === 's' },
  { keys: '?', what: 'Show or hide this sheet', command: 'help', match: (e) => e.key === '?' },
];

export function shortcutSheet() {
  const esc = (s) => s.replace(/&/g, '&amp;').replace(/</g, '&lt;');
  const rows = KEYS.map((k) => `<tr><td>${k.keys.split(', ').map((x) => `<kbd>${esc(x)}</kbd>`).join(' ')}</td><td>${esc(k.what)}</td></tr>`).join('');
  return `<h2>Keyboard shortcuts</h2><table>${rows}</table>`;
}

// Starts `slp lsp` for SLP programs (docs/editors.md, "VS Code").
const vscode = require('vscode');
const { LanguageClient } = require('vscode-languageclient/node');

let client;

exports.activate = function activate() {
  const settings = vscode.workspace.getConfiguration('slp');
  const learnedModel = settings.get('learnedModel');
  client = new LanguageClient(
    'slp',
    'SLP',
    { command: settings.get('command') || 'slp', args: ['lsp'] },
    {
      documentSelector: [{ scheme: 'file', language: 'slp' }],
      initializationOptions: learnedModel ? { learnedModel } : {},
    });
  return client.start();
};

exports.deactivate = function deactivate() {
  return client ? client.stop() : undefined;
};
